#!/usr/bin/env bash
# Installs the Debian 12 packages softpath builds with (run as root, or with sudo available).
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
  libgtest-dev libgmock-dev libbenchmark-dev python3 python3-matplotlib ompl-demos \
  clang libclang-rt-14-dev
