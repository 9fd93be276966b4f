"""softpath from Python: load a config, run it, read what it wrote (docs/python.md).

    import softpath
    run = softpath.run("experiments/ball_in_cup.yaml", seed=1, out="/tmp/bic")
    print(run.result["success"], run.log()["volume"][-1], run.frames().shape)

Configs go through the CLI's own loader and validation: bad input raises softpath.InputError
with the message `softpath run` prints after "error: ". A run writes the same output directory as
`softpath run` (result.json, log.csv, frames/, roadmap.json); open_run() reads one written by
either.
"""
import json
import os
import re

import numpy as np

from ._softpath import InputError, IoError, StepRecord  # noqa: F401
from . import _softpath

__all__ = ["Config", "InputError", "IoError", "Run", "StepRecord", "load", "open_run", "run"]


def _override_strings(overrides):
    """--set strings from a dict {key.path: value} (values as JSON, which is YAML) or a list."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{key}={json.dumps(value)}" for key, value in overrides.items()]
    return [str(o) for o in overrides]


class Config:
    """A validated experiment config, as `softpath validate` would accept it."""

    def __init__(self, source, overrides=None, base_dir=None):
        self._source = source
        self._base_dir = base_dir
        self._overrides = _override_strings(overrides)
        if isinstance(source, dict):
            # Through the same loader as a file: JSON text is YAML. Mesh paths resolve against
            # base_dir (the working directory by default), as they do against a file's folder.
            self._cfg = _softpath.parse_config(json.dumps(source), "<dict>",
                                               os.path.abspath(base_dir or os.getcwd()),
                                               self._overrides)
        else:
            self._cfg = _softpath.load_config(os.fspath(source), self._overrides)

    def override(self, overrides=None, **keys):
        """A new Config with more --set overrides: a dict {"simulation.max_steps": 100}, a list of
        "key.path=value" strings, or top-level keys as keywords (seed=3)."""
        more = _override_strings(overrides) + _override_strings(keys)
        return Config(self._source, self._overrides + more, self._base_dir)

    @property
    def name(self):
        return self._cfg.name

    @property
    def seed(self):
        return self._cfg.seed

    def to_dict(self):
        """Every key with its default spelled out, as result.json's "config"."""
        return json.loads(self._cfg.to_json())

    def to_yaml(self):
        return self._cfg.to_yaml()

    def __repr__(self):
        return f"<softpath.Config {self.name!r} seed {self.seed}>"


def load(config, overrides=None, base_dir=None):
    """A Config from a YAML path, a dict in the config file's structure, or a Config."""
    if isinstance(config, Config):
        return config.override(overrides) if overrides else config
    return Config(config, overrides, base_dir)


class Run:
    """One output directory of `softpath run` or softpath.run()."""

    def __init__(self, out_dir, exit_code=None, line=None):
        self.out_dir = os.path.abspath(out_dir)
        self.exit_code = exit_code
        self.line = line
        with open(os.path.join(self.out_dir, "result.json")) as f:
            self.result = json.load(f)

    @property
    def success(self):
        return bool(self.result["success"])

    def log(self):
        """log.csv as a dict of numpy arrays, one per column (step, t, volume, ...)."""
        path = os.path.join(self.out_dir, "log.csv")
        with open(path) as f:
            header = f.readline().strip().split(",")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        return {name: data[:, i] for i, name in enumerate(header)}

    def frame_steps(self):
        """The steps of the frames in frames/, in order."""
        folder = os.path.join(self.out_dir, "frames")
        if not os.path.isdir(folder):
            return []
        steps = [int(m.group(1)) for f in os.listdir(folder)
                 if (m := re.fullmatch(r"frame_(\d+)\.obj", f))]
        return sorted(steps)

    def frames(self):
        """The node positions of every frame: an array (n_frames, n_nodes, 3)."""
        folder = os.path.join(self.out_dir, "frames")
        frames = []
        for step in self.frame_steps():
            with open(os.path.join(folder, f"frame_{step:06d}.obj")) as f:
                frames.append([[float(x) for x in line.split()[1:4]]
                               for line in f if line.startswith("v ")])
        n_nodes = self.result.get("robot_nodes", 0)
        return np.array(frames, dtype=float).reshape(len(frames), n_nodes, 3)

    def roadmap(self):
        """roadmap.json as a dict: milestones, links, start, goal and the paths estimated."""
        with open(os.path.join(self.out_dir, "roadmap.json")) as f:
            return json.load(f)

    def __repr__(self):
        return f"<softpath.Run {self.out_dir!r} success {self.success}>"


def open_run(out_dir):
    """The Run of an output directory written earlier (by the CLI or by run())."""
    return Run(out_dir)


def run(config, out=None, seed=None, overrides=None, on_step=None, progress=False):
    """Runs a config as `softpath run CONFIG --seed SEED --out OUT` does and returns its Run.

    config: a path, a dict or a Config. out: the output directory (default out/NAME, as the
    CLI's). on_step(record): called after every step with a StepRecord; return False to stop the
    run there (it ends "interrupted", its output written). Ctrl-C stops the run the same way and
    then raises KeyboardInterrupt; an exception in on_step is raised once the output is written.
    """
    cfg = load(config, overrides)
    if seed is not None:
        cfg = cfg.override(seed=int(seed))
    out = out or os.path.join("out", cfg.name)
    exit_code, line, _ = _softpath.run(cfg._cfg, os.fspath(out), on_step, progress)
    return Run(out, exit_code, line)
