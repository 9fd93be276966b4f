#!/usr/bin/python3
"""Checks experiments/benchmark/generate.py and experiments/run_benchmark.py.

Usage: test_benchmark.py --binary PATH/softpath --source REPO_ROOT

The generator on a few cases (coarse grid): closed, watertight scenes that softpath accepts, the
measured narrowest passage against each family's formula, a scaled scene against its original,
a passage measured in a measure_box, start and goal clearance, the robot's R against softpath's,
byte-identical output on a second run. The committed corpus.json against the corpus's design
(at least 30 cases; spreads of passage, scene and robot sizes; robot kinds; rigid share).
The frame check on a crafted frame pushed into an obstacle. The runner on one short case with one
seed: its page, its JSON and its picture against the run's result.json.

Exit code 77 (ctest SKIP_RETURN_CODE) when numpy, scipy or matplotlib is missing, 0 when every
check passes, 1 otherwise.
"""
import argparse
import filecmp
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

try:
    import numpy as np
    import scipy  # noqa: F401
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image
except ImportError as e:
    print(f"skipped: needs numpy, scipy and matplotlib for {sys.executable} ({e}); scripts/install-deps.sh installs them")
    sys.exit(77)

ARGS = None
PYTHON = sys.executable
CASES = ["duct_z", "sieve", "constriction", "bug_trap", "sieve_x06", "slot_plate"]
STEP = 0.1


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, **kw)


def markdown_rows(text, heading):
    lines = text.splitlines()
    i = lines.index(f"## {heading}")
    while not lines[i].startswith("|"):
        i += 1
    cells = lambda line: [c.strip() for c in line.strip().strip("|").split("|")]
    header = cells(lines[i])
    return [dict(zip(header, cells(line))) for line in lines[i + 2:] if line.startswith("|")]


class Generator(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="softpath_bench_gen_")
        cls.outs = [os.path.join(cls.tmp, name) for name in ("a", "b")]
        for out in cls.outs:
            p = run([PYTHON, os.path.join(ARGS.source, "experiments", "benchmark", "generate.py"), "--out", out,
                     "--cases", ",".join(CASES), "--grid-step", str(STEP)])
            assert p.returncode == 0, p.stdout + p.stderr
        with open(os.path.join(cls.outs[0], "corpus.json")) as f:
            cls.corpus = {c["name"]: c for c in json.load(f)["cases"]}
        sys.path.insert(0, os.path.join(ARGS.source, "experiments", "benchmark"))

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_output_is_deterministic(self):
        for sub in ("scenes", "robots"):
            a, b = (os.path.join(out, sub) for out in self.outs)
            names = sorted(os.listdir(a))
            self.assertEqual(names, sorted(os.listdir(b)))
            _, mismatch, errors = filecmp.cmpfiles(a, b, names, shallow=False)
            self.assertEqual((mismatch, errors), ([], []))
        self.assertTrue(filecmp.cmp(*(os.path.join(out, "corpus.json") for out in self.outs), shallow=False))

    def test_scenes_are_closed_and_accepted(self):
        import meshes
        for name in CASES:
            mesh = meshes.read_obj(os.path.join(self.outs[0], "scenes", f"{name}.obj"))
            self.assertEqual(meshes.closure_defects(mesh), (0, 0), name)
            self.assertGreater(meshes.signed_volume(mesh), 0, name)
            p = run([ARGS.binary, "validate", os.path.join(self.outs[0], "scenes", f"{name}.yaml")])
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            self.assertIn("obstacles: ", p.stdout)
            self.assertNotIn("open", p.stdout, name)
            self.assertNotIn("warning", p.stdout, name)

    def test_measured_passage_matches_the_formula(self):
        for name in CASES:
            np_ = self.corpus[name]["narrowest_passage"]
            self.assertIsNotNone(np_["formula"], name)
            self.assertLessEqual(abs(np_["radius"] - np_["formula"]), STEP, name)
            self.assertTrue(np_["agrees_with_formula"], name)
        # The sieve's holes are 0.6, 0.8 and 1.0 wide: the bottleneck is the widest one's.
        self.assertGreater(self.corpus["sieve"]["narrowest_passage"]["radius"], 0.4)

    def test_robots_are_sized_from_the_passage(self):
        import meshes
        for name in CASES:
            c = self.corpus[name]
            self.assertAlmostEqual(c["robot"]["width"], c["ratio"] * 2 * c["narrowest_passage"]["radius"], places=3)
            self.assertEqual(c["fits_rigidly"], c["ratio"] < 1)
            if "mesh" in c["robot"]:
                mesh = meshes.read_obj(os.path.join(self.outs[0], c["robot"]["mesh"]))
                self.assertEqual(meshes.closure_defects(mesh), (0, 0), name)
                self.assertTrue(300 <= len(mesh[1]) <= 800, len(mesh[1]))
                self.assertAlmostEqual(c["robot"]["measured_width"], c["robot"]["width"], delta=0.02 * c["robot"]["width"])

    def test_scaled_scene_is_the_original_scaled(self):
        a, b = self.corpus["sieve"], self.corpus["sieve_x06"]
        self.assertEqual((a["scale"], b["scale"]), (1.0, 0.6))
        self.assertEqual(b["params"]["scale"], 0.6)
        for k in ("min", "max"):
            np.testing.assert_allclose(b["workspace"][k], np.multiply(a["workspace"][k], 0.6), atol=1e-4)
        np.testing.assert_allclose(b["start"], np.multiply(a["start"], 0.6), atol=1e-4)
        self.assertAlmostEqual(b["narrowest_passage"]["formula"], 0.6 * a["narrowest_passage"]["formula"], places=4)
        self.assertLessEqual(abs(b["narrowest_passage"]["radius"] - 0.6 * a["narrowest_passage"]["radius"]), STEP)
        self.assertAlmostEqual(b["scene_size"], 0.6 * a["scene_size"], places=3)

    def test_passage_in_a_measure_box(self):
        c = self.corpus["slot_plate"]
        box = c["narrowest_passage"]["measure_box"]
        for p in (c["start"], c["goal"]):
            self.assertTrue(np.all(np.greater_equal(p, box[0])) and np.all(np.less_equal(p, box[1])), (p, box))
        self.assertGreater(c["scene_size"], 40)
        self.assertLess(np.prod(np.subtract(box[1], box[0])), 0.1 * np.prod(np.subtract(c["workspace"]["max"], c["workspace"]["min"])))
        self.assertTrue(c["narrowest_passage"]["agrees_with_formula"])
        # Start and goal are not in line with the slot: the straight segment hits the plate.
        z = c["params"]["z"] + c["params"]["thickness"] / 2
        s, g = np.array(c["start"]), np.array(c["goal"])
        cross = s + (g - s) * (z - s[2]) / (g[2] - s[2])
        centre, size = np.array(c["params"]["at"]), np.array(c["params"]["slot"])
        self.assertTrue(np.any(np.abs(cross[:2] - centre) > size / 2), cross)

    def test_start_and_goal_clear_the_obstacles(self):
        import meshes
        import passage
        for name in CASES:
            c = self.corpus[name]
            mesh = meshes.read_obj(os.path.join(self.outs[0], c["obstacle_files"][0]))
            for p in (c["start"], c["goal"]):
                self.assertGreaterEqual(passage.exact_clearance(mesh, p), 1.2 * c["robot"]["width"] / 2 - 1e-6, (name, p))

    def test_robot_R_matches_softpath(self):
        for name in CASES:
            p = run([ARGS.binary, "validate", os.path.join(self.outs[0], "scenes", f"{name}.yaml")])
            line = next(line for line in p.stdout.splitlines() if line.strip().startswith("robot:"))
            R = float(line.split("radius")[1].split(",")[0])
            self.assertAlmostEqual(self.corpus[name]["robot"]["R"], R, delta=0.02 * R, msg=name)

    def test_robot_kinds(self):
        import robots
        for kind, subdivisions in (("ball_s1", 1), ("ball", 2), ("ball_s3", 3)):
            shape, info = robots.robot(kind, 1.0, (0, 0, 1), self.tmp, "unused")
            self.assertEqual(shape["icosphere"]["subdivisions"], subdivisions)
            self.assertEqual(info["triangles"], 20 * 4 ** subdivisions)
            self.assertTrue(0.9 * 0.5 < info["R"] < 0.5, info)
        for kind, length in (("capsule_l4", 4.0), ("capsule_l6", 6.0)):
            shape, info = robots.robot(kind, 1.0, (0, 0, 1), self.tmp, "unused")
            self.assertAlmostEqual(shape["cylinder"]["length"], 0.5 * length)
            self.assertTrue(shape["cylinder"]["round_ends"])
            self.assertAlmostEqual(info["R"], 0.5 * (0.75 * (length - 2) + 1) ** (1 / 3), places=6)

    def test_configs_have_no_controller_keys(self):
        import yaml
        for name in CASES:
            with open(os.path.join(self.outs[0], "scenes", f"{name}.yaml")) as f:
                cfg = yaml.safe_load(f)
            self.assertEqual(set(cfg), {"name", "seed", "workspace", "obstacles", "robot", "output"}, name)
            self.assertEqual(set(cfg["robot"]), {"shape", "start", "goal"}, name)
            self.assertEqual(set(cfg["output"]), {"frames_every"}, name)


class CorpusDesign(unittest.TestCase):
    """The committed corpus (experiments/benchmark/corpus.json) covers what it is meant to."""

    @classmethod
    def setUpClass(cls):
        with open(os.path.join(ARGS.source, "experiments", "benchmark", "corpus.json")) as f:
            cls.cases = json.load(f)["cases"]

    def test_size_and_spreads(self):
        c = self.cases
        self.assertGreaterEqual(len(c), 30)
        self.assertEqual(len({x["name"] for x in c}), len(c))
        radii = [x["narrowest_passage"]["radius"] for x in c]
        self.assertLessEqual(min(radii), 0.3)
        self.assertGreaterEqual(max(radii), 2.4)
        sizes = [x["scene_size"] for x in c]
        self.assertLessEqual(min(sizes), 5)
        self.assertGreaterEqual(max(sizes), 45)
        R = [x["robot"]["R"] for x in c]
        self.assertLessEqual(min(R), 0.35)
        self.assertGreaterEqual(max(R), 1.9)
        rigid = sum(x["fits_rigidly"] for x in c) / len(c)
        self.assertTrue(0.25 <= rigid <= 0.36, rigid)
        wide = [x for x in c if 0.4 <= x["ratio"] <= 0.7]
        self.assertGreaterEqual(len({x["family"] for x in wide}), 5)
        self.assertTrue(all(x["ratio"] <= 1.4 for x in c))

    def test_robot_kinds_and_scale_pairs(self):
        kinds = {x["robot"]["shape"] for x in self.cases}
        self.assertTrue({"ball", "ball_s1", "ball_s3", "capsule", "capsule_l4", "capsule_l6", "ellipsoid", "peanut"} <= kinds,
                        kinds)
        by_name = {x["name"]: x for x in self.cases}
        a, b = by_name["elbow_capsule"], by_name["elbow_capsule_x5"]
        self.assertEqual((a["scale"], b["scale"], a["ratio"], a["robot"]["shape"]), (1.0, 5.0, b["ratio"], b["robot"]["shape"]))
        self.assertAlmostEqual(b["robot"]["R"], 5 * a["robot"]["R"], delta=0.01 * b["robot"]["R"])
        self.assertAlmostEqual(b["narrowest_passage"]["radius"], 5 * a["narrowest_passage"]["radius"],
                               delta=b["narrowest_passage"]["grid_step"])

    def test_grid_step_is_relative_to_the_passage(self):
        for x in self.cases:
            p = x["narrowest_passage"]
            r = p["formula"] or p["radius"]
            self.assertLessEqual(p["grid_step"], r / 7, x["name"])
            if p["formula"] is not None:
                self.assertTrue(p["agrees_with_formula"], x["name"])


class FrameCheck(unittest.TestCase):
    def setUp(self):
        sys.path.insert(0, os.path.join(ARGS.source, "experiments", "benchmark"))
        self.tmp = tempfile.mkdtemp(prefix="softpath_bench_frames_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_detects_a_node_inside_an_obstacle(self):
        import frame_check
        import meshes
        block = meshes.merge([meshes.box((0, 0, 0), (4, 4, 1)), meshes.box((3, 3, 0.5), (5, 5, 2))])  # overlapping parts
        meshes.write_obj(os.path.join(self.tmp, "scene.obj"), block)
        os.makedirs(os.path.join(self.tmp, "frames"))
        ball = meshes.icosphere(1, 0.3, (2, 2, 2))
        meshes.write_obj(os.path.join(self.tmp, "frames", "frame_000000.obj"), ball)
        clean = frame_check.check_run(self.tmp, 0.01)
        self.assertTrue(clean["clean"], clean)
        self.assertEqual(clean["frames"], 1)
        # Push one node 0.2 into the block (0.2 below its top face) and another into the overlap.
        V, F = ball
        V = V.copy()
        V[0] = (2.0, 2.0, 0.8)
        V[1] = (3.5, 3.5, 0.75)  # inside both parts: 0.25 from the first's top face, 0.25 from the second's bottom
        meshes.write_obj(os.path.join(self.tmp, "frames", "frame_000010.obj"), (V, F))
        dirty = frame_check.check_run(self.tmp, 0.01)
        self.assertFalse(dirty["clean"])
        self.assertEqual(dirty["nodes_over"], 2)
        self.assertEqual(dirty["worst_frame"], "frame_000010.obj")
        self.assertAlmostEqual(dirty["max_depth"], 0.25, places=6)
        # Within a tolerance larger than the depth it is clean again.
        self.assertTrue(frame_check.check_run(self.tmp, 0.3)["clean"])

    def test_distance_and_winding_against_a_box(self):
        import frame_check
        import meshes
        lo, hi = np.array([0.0, 0, 0]), np.array([2.0, 1, 3])
        box = meshes.box(lo, hi)
        P = np.random.default_rng(5).uniform(-1, 4, (400, 3))
        inside = np.all((P > lo) & (P < hi), axis=1)
        w = frame_check.winding_numbers(P, box[0][box[1]])
        np.testing.assert_array_equal(w > 0.5, inside)
        outside_gap = np.maximum(np.maximum(lo - P, P - hi), 0)
        expected = np.where(inside, np.min(np.minimum(P - lo, hi - P), axis=1), np.linalg.norm(outside_gap, axis=1))
        np.testing.assert_allclose(frame_check.distances(P, box[0][box[1]]), expected, atol=1e-12)


class Runner(unittest.TestCase):
    def test_runs_one_case_and_writes_the_page(self):
        tmp = tempfile.mkdtemp(prefix="softpath_bench_run_")
        try:
            doc, js, out = os.path.join(tmp, "bench.md"), os.path.join(tmp, "bench.json"), os.path.join(tmp, "out")
            p = run([PYTHON, os.path.join(ARGS.source, "experiments", "run_benchmark.py"), "--binary", ARGS.binary,
                     "--cases", "bug_trap", "--seeds", "1", "--out", out, "--doc", doc, "--json", js],
                    cwd=ARGS.source)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            self.assertIn("bug_trap seed 1:", p.stderr)
            with open(os.path.join(out, "bug_trap", "seed_1", "result.json")) as f:
                r = json.load(f)
            with open(doc) as f:
                text = f.read()
            rows = markdown_rows(text, "Cases")
            self.assertEqual(len(rows), 1)
            row = rows[0]
            self.assertEqual(row["case"], "bug_trap")
            self.assertEqual(row["success"], "1/1" if r["success"] else "0/1")
            self.assertAlmostEqual(float(row["median time (s)"]), r["timing"]["total_s"], delta=0.005 * r["timing"]["total_s"] + 1e-3)
            self.assertAlmostEqual(float(row["peak strain"]), r["physics"]["max_strain"], delta=0.005)
            self.assertTrue(row["frame check"].startswith("clean 1/1") or "dirty" in row["frame check"], row)
            self.assertIn("## Totals", text)
            self.assertIn("--cases bug_trap --seeds 1", text)
            self.assertNotIn(tmp, text)  # no machine temp path on the page
            self.assertNotIn("/tmp", text)
            with open(js) as f:
                runs = json.load(f)["runs"]
            self.assertEqual(len(runs), 1)
            self.assertEqual(runs[0]["frame_check"]["frames"], len(os.listdir(os.path.join(out, "bug_trap", "seed_1", "frames"))))
            self.assertEqual(runs[0]["total_s"], r["timing"]["total_s"])
            png = os.path.join(tmp, "bench", "bug_trap.png")
            image = matplotlib.image.imread(png)
            self.assertEqual(image.shape[:2], (600, 800))
            self.assertIn("bench/bug_trap.png", text)
        finally:
            shutil.rmtree(tmp, ignore_errors=True)

    def test_rejects_an_unknown_case(self):
        p = run([PYTHON, os.path.join(ARGS.source, "experiments", "run_benchmark.py"), "--binary", ARGS.binary,
                 "--cases", "nowhere", "--doc", os.path.join(tempfile.gettempdir(), "never_written.md")])
        self.assertEqual(p.returncode, 2)
        self.assertIn("unknown case", p.stderr)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--binary", required=True)
    ap.add_argument("--source", required=True)
    ARGS, rest = ap.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
