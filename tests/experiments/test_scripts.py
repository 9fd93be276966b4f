#!/usr/bin/python3
"""Checks experiments/plot_run.py, run_scenarios.py and compare_integrators.py on real Ball in Cup runs.

Usage: test_scripts.py --binary PATH/softpath --source REPO_ROOT

Exit code 77 (ctest SKIP_RETURN_CODE) when matplotlib or numpy is missing, 0 when every check
passes, 1 otherwise.
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

try:
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image
except ImportError as e:
    print(f"skipped: needs matplotlib and numpy for {sys.executable} ({e}); scripts/install-deps.sh installs them")
    sys.exit(77)

ARGS = None
PYTHON = sys.executable


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, **kw)


def markdown_table(text, heading):
    """The first table after `## heading`: a list of {column: cell} dicts."""
    lines = text.splitlines()
    i = lines.index(f"## {heading}")
    while not lines[i].startswith("|"):
        i += 1
    cells = lambda line: [c.strip() for c in line.strip().strip("|").split("|")]
    header = cells(lines[i])
    rows = []
    for line in lines[i + 2:]:
        if not line.startswith("|"):
            break
        rows.append(dict(zip(header, cells(line))))
    return rows


def median_of(cell):
    """'1.3 (1.27–1.33)' or '1.3' -> 1.3"""
    return float(cell.split(" ")[0])


class Scripts(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="softpath_scripts_")
        cls.config = os.path.join(ARGS.source, "experiments", "ball_in_cup.yaml")
        cls.run_dir = os.path.join(cls.tmp, "run")
        p = run([ARGS.binary, "run", cls.config, "--seed", "1", "--out", cls.run_dir, "--quiet"])
        assert p.returncode == 0, p.stdout + p.stderr
        with open(os.path.join(cls.run_dir, "result.json")) as f:
            cls.result = json.load(f)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def script(self, name, *args, cwd=None):
        return run([PYTHON, os.path.join(ARGS.source, "experiments", name), *args], cwd=cwd)

    def assert_picture(self, path, width=960, height=720):
        self.assertTrue(os.path.isfile(path), path)
        image = matplotlib.image.imread(path)
        self.assertEqual(image.shape[:2], (height, width), path)
        rgb = image[:, :, :3]
        self.assertGreater(float(rgb.std()), 0.05, f"{path} is nearly uniform")
        not_white = float((rgb.min(axis=2) < 0.9).mean())
        self.assertGreater(not_white, 0.05, f"{path} is nearly blank: {not_white:.3f} of its pixels are not white")
        return rgb

    def test_plot_run_draws_snapshots_and_time_series(self):
        png = os.path.join(self.tmp, "png")
        p = self.script("plot_run.py", self.run_dir, "--out", png)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("frames at steps 0, ", p.stdout)
        snapshot = self.assert_picture(os.path.join(png, "ball_in_cup.png"))
        self.assert_picture(os.path.join(png, "ball_in_cup_timeseries.png"))
        # Coloured by strain, two frames: a different picture of the same size.
        p = self.script("plot_run.py", self.run_dir, "--out", os.path.join(self.tmp, "strain"), "--color-by",
                        "strain", "--frames", "0,100%", "--elev", "10", "--azim", "30")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn(f"frames at steps 0, {self.result['timing']['steps']})", p.stdout)
        strain = self.assert_picture(os.path.join(self.tmp, "strain", "ball_in_cup.png"))
        self.assertGreater(float(np.abs(strain - snapshot).mean()), 0.01)

    def test_plot_run_rejects_missing_input(self):
        p = self.script("plot_run.py", os.path.join(self.tmp, "nowhere"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("no such output directory", p.stderr)
        partial = os.path.join(self.tmp, "partial")
        shutil.copytree(self.run_dir, partial)
        os.remove(os.path.join(partial, "log.csv"))
        p = self.script("plot_run.py", partial)
        self.assertEqual(p.returncode, 2)
        self.assertIn("missing log.csv", p.stderr)
        p = self.script("plot_run.py", self.run_dir, "--frames", "0,half", "--out", os.path.join(self.tmp, "bad"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("'half' is neither N% nor a step number", p.stderr)

    def test_run_scenarios_writes_the_runs_numbers(self):
        md = os.path.join(self.tmp, "results.md")
        out = os.path.join(self.tmp, "scenarios")
        # From the repository's root with the config's relative path, as in docs/usage.md.
        p = self.script("run_scenarios.py", "--seeds", "1", "--configs", "experiments/ball_in_cup.yaml",
                        "--results-md", md, "--out", out, "--binary", ARGS.binary, cwd=ARGS.source)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(os.path.join(out, "ball_in_cup", "seed_1", "result.json")) as f:
            r = json.load(f)
        with open(md) as f:
            text = f.read()
        rows = markdown_table(text, "Ours")
        self.assertEqual(len(rows), 1, rows)
        row = rows[0]
        self.assertEqual(row["scenario"], "Ball in Cup")
        self.assertEqual(int(row["obstacle tris"]), r["obstacle_triangles"])
        self.assertEqual(int(row["robot tris"]), r["robot_triangles"])
        self.assertEqual(int(row["steps"]), r["timing"]["steps"])
        self.assertEqual(int(row["replans"]), r["path"]["replans"])
        self.assertEqual(row["success"], "1/1" if r["success"] else "0/1")
        t = r["timing"]
        for column, value in [("mean step (ms)", 1e3 * t["mean_step_s"]), ("simulation (s)", t["simulation_s"]),
                              ("total (s)", t["total_s"]),
                              ("path estimation (s)", t["roadmap_s"] + t["path_estimation_s"]),
                              ("max volume error", r["physics"]["max_volume_error"]),
                              ("max penetration", r["physics"]["max_penetration"]),
                              ("contact tolerance", r["resolved"]["contact_tolerance"])]:
            self.assertTrue(math.isclose(median_of(row[column]), value, rel_tol=6e-3, abs_tol=1e-12),
                            f"{column}: {row[column]} against {value}")
        self.assertGreater(median_of(row["CPU (s)"]), 0.0)  # the run's own CPU time, measured by the script
        paper = markdown_table(text, "The paper's Table I")
        self.assertEqual([x["mean step (ms)"] for x in paper], ["15", "77", "37", "68"])
        self.assertEqual([x["total (s)"] for x in paper], ["42.5", "334.16", "653.958", "1408.24"])
        ratio = markdown_table(text, "Paper / ours")[0]["mean step"]
        self.assertTrue(math.isclose(float(ratio.split()[0].rstrip("×")), 15.0 / (1e3 * t["mean_step_s"]), rel_tol=0.02, abs_tol=0.5),
                        ratio)
        self.assertIn("--seeds 1 --configs", text)  # the command that made it
        self.assertNotIn(self.tmp, text)  # folders of this machine are not named
        # The machine-readable copies beside it.
        with open(os.path.join(self.tmp, "results.json")) as f:
            j = json.load(f)
        self.assertEqual(j["scenarios"][0]["successes"], int(r["success"]))
        self.assertEqual(j["runs"][0]["mean_step_s"], t["mean_step_s"])
        with open(os.path.join(self.tmp, "results.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(len(rows), 1)
        self.assertEqual(float(rows[0]["total_s"]), t["total_s"])
        self.assertEqual(int(rows[0]["steps"]), t["steps"])

    def test_run_scenarios_rejects_a_missing_config(self):
        p = self.script("run_scenarios.py", "--configs", os.path.join(self.tmp, "nope.yaml"), "--binary", ARGS.binary,
                        "--results-md", os.path.join(self.tmp, "never.md"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("no such config", p.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.tmp, "never.md")))

    def test_compare_integrators_tabulates_the_chosen_configurations(self):
        p = self.script("compare_integrators.py", "--binary", ARGS.binary, "--reps", "1", "--match", "never dt 0.0025",
                        "--match", "when_needed", "--out", os.path.join(self.tmp, "compare"))
        self.assertEqual(p.returncode, 0, p.stderr)
        rows = [line for line in p.stdout.splitlines() if line.startswith("|")]
        header = [c.strip() for c in rows[0].strip("|").split("|")]
        self.assertEqual(header[:3], ["stiffness", "configuration", "success"])
        body = [dict(zip(header, [c.strip() for c in line.strip("|").split("|")])) for line in rows[2:]]
        self.assertEqual([(r["stiffness"], r["configuration"]) for r in body],
                         [("200", "explicit dt 0.002"), ("200", "implicit when_needed dt 0.0025 (default)"),
                          ("200", "implicit never dt 0.0025"), ("2000", "explicit dt 0.0005"),
                          ("2000", "implicit when_needed dt 0.0025")])
        for row in body:
            self.assertEqual(row["success"], "1/1", row)  # these all reach the goal
            self.assertGreater(float(row["wall / simulated s"]), 0)
            if row["configuration"].startswith("explicit"):
                self.assertEqual(row["explicit ÷ this"], "1.00")  # the baseline of its stiffness
        self.assertEqual({row["stiffness"] for row in body}, {"200", "2000"})

    def test_compare_integrators_rejects_a_missing_binary(self):
        p = self.script("compare_integrators.py", "--binary", os.path.join(self.tmp, "nope"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("no softpath binary", p.stderr)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--binary", required=True)
    ap.add_argument("--source", required=True)
    ARGS, rest = ap.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
