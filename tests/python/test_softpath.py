#!/usr/bin/python3
"""The Python module (docs/python.md) against the CLI: the same result.json for the same config
and seed, the CLI's messages on bad input, a callback that stops a run, Ctrl-C, the GIL released
while a run steps, and the results as numpy arrays.

  PYTHONPATH=BUILD/python test_softpath.py --binary BUILD/experiments/softpath --source SRC
"""
import argparse
import json
import os
import signal
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np

ARGS = None


def compare_results():
    """scripts/compare_results.py's comparison: every key but timings and machine details."""
    sys.path.insert(0, os.path.join(ARGS.source, "scripts"))
    import compare_results as c
    return c


class PythonModuleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        import softpath
        cls.sp = softpath
        cls.tmp = tempfile.TemporaryDirectory(prefix="softpath-python-")
        cls.ball = os.path.join(ARGS.source, "experiments", "ball_in_cup.yaml")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def out(self, name):
        return os.path.join(self.tmp.name, name)

    def cli(self, *args):
        return subprocess.run([ARGS.binary, *args], capture_output=True, text=True, timeout=300)

    def cli_message(self, *args):
        """The message the CLI prints for bad input (exit 2), without its "error: "."""
        proc = self.cli(*args)
        self.assertEqual(proc.returncode, 2, proc.stderr)
        line = proc.stderr.strip().splitlines()[-1]
        self.assertTrue(line.startswith("error: "), line)
        return line[len("error: "):]

    def test_ball_in_cup_same_result_as_cli(self):
        proc = self.cli("run", self.ball, "--seed", "3", "--out", self.out("cli"), "--quiet")
        self.assertEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        run = self.sp.run(self.ball, seed=3, out=self.out("python"))
        self.assertEqual(run.exit_code, 0)
        self.assertTrue(run.success)
        c = compare_results()
        with open(os.path.join(self.out("cli"), "result.json")) as f:
            cli = c.strip(json.load(f))
        diffs = list(c.differences(cli, c.strip(run.result)))
        self.assertEqual(diffs, [], "result.json differs between the CLI and Python")
        # The same frames, to the digits written.
        for name in sorted(os.listdir(os.path.join(self.out("cli"), "frames"))):
            with open(os.path.join(self.out("cli"), "frames", name)) as a, \
                    open(os.path.join(self.out("python"), "frames", name)) as b:
                self.assertEqual(a.read(), b.read(), name)

    def test_results_as_arrays(self):
        run = self.sp.run(self.ball, seed=1, out=self.out("arrays"))
        steps = run.result["timing"]["steps"]
        log = run.log()
        self.assertEqual(len(log["step"]), steps + 1)
        np.testing.assert_array_equal(log["step"], np.arange(steps + 1))
        self.assertLess(np.max(np.abs(log["volume"] / log["volume"][0] - 1)),
                        run.result["physics"]["max_volume_error"] + 1e-6)
        frames = run.frames()
        nodes = run.result["robot_nodes"]
        self.assertEqual(frames.shape, (len(run.frame_steps()), nodes, 3))
        self.assertEqual(run.frame_steps()[-1], steps)
        # The last frame is where the log's last row has the robot: the mean of its nodes within
        # a thousandth of the radius of the (mass-weighted) centroid logged.
        last = np.array([log["cx"][-1], log["cy"][-1], log["cz"][-1]])
        np.testing.assert_allclose(frames[-1].mean(axis=0), last, atol=1e-3)
        self.assertGreater(np.linalg.norm(frames[-1].mean(axis=0) - frames[0].mean(axis=0)), 1)
        roadmap = run.roadmap()
        self.assertEqual(len(roadmap["milestones"]), run.result["roadmap"]["milestones"])
        # open_run reads the same directory.
        self.assertEqual(self.sp.open_run(run.out_dir).result, run.result)

    def test_dict_and_overrides_load_the_same_config(self):
        from_file = self.sp.load(self.ball)
        as_dict = from_file.to_dict()
        from_dict = self.sp.load(as_dict, base_dir=os.path.dirname(self.ball))
        self.assertEqual(from_dict.to_dict(), as_dict)
        changed = from_file.override({"simulation.max_steps": 50}, seed=7)
        self.assertEqual(changed.to_dict()["simulation"]["max_steps"], 50)
        self.assertEqual(changed.seed, 7)
        self.assertEqual(from_file.to_dict()["simulation"]["max_steps"],
                         as_dict["simulation"]["max_steps"])

    def test_bad_input_raises_the_cli_message(self):
        bad = self.out("bad.yaml")
        with open(self.ball) as f, open(bad, "w") as g:
            g.write(f.read().replace("simulation:", "simulation:\n  dtt: 0.1", 1))
        want = self.cli_message("validate", bad)
        with self.assertRaises(self.sp.InputError) as caught:
            self.sp.load(bad)
        self.assertEqual(str(caught.exception), want)
        self.assertIn("dtt", want)
        # An override, through --set and through Python.
        want = self.cli_message("run", self.ball, "--set", "simulation.dt=-1", "--out", self.out("x"))
        with self.assertRaises(self.sp.InputError) as caught:
            self.sp.run(self.ball, overrides=["simulation.dt=-1"], out=self.out("x"))
        self.assertEqual(str(caught.exception), want)
        # A dict is named <dict> where a file would be.
        with self.assertRaises(self.sp.InputError) as caught:
            self.sp.load({"name": "x", "simulation": {"dtt": 0.1}})
        self.assertIn("<dict>", str(caught.exception))
        self.assertIn("dtt", str(caught.exception))
        self.assertTrue(issubclass(self.sp.InputError, ValueError))

    def test_callback_stops_early(self):
        seen = []

        def on_step(record):
            seen.append(record.step)
            return record.step < 20

        run = self.sp.run(self.ball, seed=1, out=self.out("early"), on_step=on_step)
        self.assertEqual(run.result["stopped"], "interrupted")
        self.assertFalse(run.success)
        self.assertEqual(run.exit_code, 1)
        self.assertEqual(run.result["timing"]["steps"], 20)
        self.assertEqual(seen, list(range(1, 21)))
        self.assertEqual(len(run.log()["step"]), 21)

    def test_callback_error_is_raised_after_the_output_is_written(self):
        def on_step(record):
            if record.step == 5:
                raise RuntimeError("stop here")

        with self.assertRaisesRegex(RuntimeError, "stop here"):
            self.sp.run(self.ball, seed=1, out=self.out("raises"), on_step=on_step)
        with open(os.path.join(self.out("raises"), "result.json")) as f:
            self.assertEqual(json.load(f)["stopped"], "interrupted")

    def test_gil_released_while_stepping(self):
        count = [0]
        done = threading.Event()

        def spin():
            while not done.is_set():
                count[0] += 1
                time.sleep(0.001)

        thread = threading.Thread(target=spin)
        thread.start()
        try:
            before = count[0]
            t0 = time.monotonic()
            self.sp.run(self.ball, seed=1, out=self.out("gil"))
            elapsed = time.monotonic() - t0
            during = count[0] - before
        finally:
            done.set()
            thread.join()
        # Sleeping 1 ms a turn, the thread turns at least 50 times a second while it may run.
        self.assertGreater(during, 50 * elapsed * 0.5, f"{during} turns in {elapsed:.2f} s")

    def test_ctrl_c_stops_a_run_cleanly(self):
        out = self.out("sigint")
        script = (f"import softpath\n"
                  f"try:\n"
                  f"    softpath.run({self.ball!r}, seed=1, out={out!r},\n"
                  f"                 overrides={{'simulation.dt': 0.000125, 'simulation.max_steps': 10000000,\n"
                  f"                             'output.frames_every': 0}})\n"
                  f"except KeyboardInterrupt:\n"
                  f"    print('KeyboardInterrupt')\n")
        proc = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE,
                                stderr=subprocess.PIPE, text=True, env=os.environ)
        log = os.path.join(out, ".softpath-staging", "log.csv")
        deadline = time.monotonic() + 120
        while not os.path.exists(log) and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.05)
        time.sleep(0.5)  # stepping
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=120)
        self.assertIn("KeyboardInterrupt", stdout, stderr)
        with open(os.path.join(out, "result.json")) as f:
            result = json.load(f)
        self.assertEqual(result["stopped"], "interrupted")
        self.assertGreater(result["timing"]["steps"], 0)


def main():
    global ARGS
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--source", required=True)
    ARGS, rest = ap.parse_known_args()
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)


if __name__ == "__main__":
    main()
