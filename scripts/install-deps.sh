#!/usr/bin/env bash
# Installs the Debian 12 packages softpath builds with (run as root, or with sudo available).
# libbullet-dev builds only the Bullet peer benchmark (docs/peer-benchmark.md).
# nodejs and npm build the viewer (softpath view); chromium and chromium-driver run softpath figures
# and the browser test.
set -euo pipefail
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO=sudo; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  build-essential cmake ninja-build ccache pkg-config \
  libeigen3-dev libsuitesparse-dev libopenblas-dev libsundials-dev libfcl-dev libnlopt-cxx-dev \
  libcgal-dev libgmp-dev libmpfr-dev libompl-dev libboost-filesystem-dev libboost-serialization-dev \
  libboost-system-dev libboost-program-options-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev \
  libgtest-dev libgmock-dev libbenchmark-dev python3 python3-matplotlib python3-numpy ompl-demos \
  chromium chromium-driver clang clang-format libclang-rt-14-dev \
  pybind11-dev python3-dev python3-pytest libassimp-dev libbullet-dev
# Debian's nodejs and npm, unless a Node.js that carries its own npm is installed already (such
# packages conflict with Debian's npm).
if ! command -v npm >/dev/null 2>&1; then
  $SUDO apt-get install -y -qq --no-install-recommends nodejs npm
fi
# playwright-core (softpath figures, the browser tests) needs Node.js 20 or later; Debian 12's own
# nodejs is 18, enough for the viewer's bundle (esbuild) but not for those.
node_major=$(node -e 'console.log(process.versions.node.split(".")[0])')
if [ "$node_major" -lt 20 ]; then
  echo "install-deps.sh: Node.js $(node --version) is older than 20: softpath figures and the browser tests need Node.js 20 or later" >&2
fi
# Slurm and munge for `softpath sweep --slurm` and its cluster test (scripts/slurm-local.sh,
# tests/cluster/): without recommends, about 13 MB. The packages' slurmctld and slurmd services
# start only with an /etc/slurm/slurm.conf, which nothing here writes; a munge service the
# package may start (with systemd) is not used: slurm-local.sh runs munged of its own.
$SUDO apt-get install -y -qq --no-install-recommends slurm-wlm munge
