"""`formsim run|battery|sweep --controller ID=python:FILE.py`: the bridge plugin runs a Python
class from the command line (an embedded interpreter). Exits 77 (ctest: skipped) when this
formsim has no --controller flag."""
import json
import math
import os
import subprocess
import sys
import tempfile
import textwrap
import unittest

from support import EXAMPLES, FOLLOW_N2

FORMSIM = os.environ.get("FORMSIM_BIN", "formsim")
FOLLOWER = os.path.join(EXAMPLES, "centre_follower.py")
OWN_DETECTOR = os.path.join(EXAMPLES, "own_detector.py")


def formsim(*args):
    return subprocess.run([FORMSIM, *args], capture_output=True, text=True, timeout=600)


def has_controller_flag(command):
    return "--controller" in formsim(command, "--help").stdout


def summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


class CliTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, name, text):
        path = os.path.join(self.dir, name)
        with open(path, "w") as f:
            f.write(textwrap.dedent(text))
        return path

    def test_run_follows(self):
        for example in (FOLLOWER, OWN_DETECTOR):
            out = os.path.join(self.dir, os.path.basename(example))
            r = formsim("run", FOLLOW_N2, "--controller", f"2=python:{example}", "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            s = summary(out)
            self.assertTrue(s["success"], s.get("failure_reason"))

    def test_run_with_params_at_45(self):
        out = os.path.join(self.dir, "at45")
        r = formsim("run", FOLLOW_N2, "--controller", f"2=python:{FOLLOWER}",
                    "--set", "controller.robots.2.params.camangle_deg=45",
                    "--set", "formation.custom.0.right_camangles_deg=[45]", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(summary(out)["success"], summary(out).get("failure_reason"))
        with open(os.path.join(out, "trajectory.csv")) as f:
            rows = [line.split(",") for line in f.read().splitlines()[1:]]
        last = {int(row[1]): (float(row[2]), float(row[3])) for row in rows[-2:]}
        self.assertAlmostEqual(math.dist(last[1], last[2]), 0.7, delta=0.07)
        # The class's telemetry reaches the trajectory: robot 2 reports friend 1.
        self.assertEqual(rows[-1][7], "1")

    def test_raising_controller_fails_the_trial(self):
        path = self.write("boom.py", """\
            import formsim

            class Boom:
                def step(self, obs):
                    raise RuntimeError("no fix")
            """)
        out = os.path.join(self.dir, "boom")
        r = formsim("run", FOLLOW_N2, "--controller", f"2=python:{path}", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        reason = summary(out)["failure_reason"]
        self.assertIn("RuntimeError: no fix", reason)
        self.assertIn("boom.py:5", reason)

    def test_ambiguous_class_fails_the_trial(self):
        path = self.write("two.py", """\
            class A:
                def step(self, obs): pass
            class B:
                def step(self, obs): pass
            """)
        out = os.path.join(self.dir, "two")
        r = formsim("run", FOLLOW_N2, "--controller", f"2=python:{path}", "--out", out)
        # The class is picked when the controller is made, at the trial's start: a failed trial.
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("found: A, B", summary(out)["failure_reason"])

    def test_initial_telemetry_through_the_bridge(self):
        good = self.write("watcher.py", """\
            import formsim
            class Watcher:
                def initial_telemetry(self):
                    return formsim.Command(watch=[1], friend_id=1)
                def step(self, obs):
                    return formsim.Command(watch=[1], friend_id=1)
            """)
        out = os.path.join(self.dir, "watcher")
        r = formsim("run", FOLLOW_N2, "--controller", f"2=python:{good}", "--out", out,
                    "--set", "duration.max_sim_s=1")
        self.assertEqual(r.returncode, 0, r.stderr)
        # Robot 2 watched its friend from the first frame: the perception rows start at t=0.
        with open(os.path.join(out, "perception.csv")) as f:
            rows = [line.split(",") for line in f.read().splitlines()[1:]]
        self.assertTrue(rows and float(rows[0][0]) == 0.0, rows[:2])
        bad = self.write("bad_initial.py", """\
            class Watcher:
                def initial_telemetry(self):
                    return 1
                def step(self, obs):
                    pass
            """)
        out = os.path.join(self.dir, "bad_initial")
        r = formsim("run", FOLLOW_N2, "--controller", f"2=python:{bad}", "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("initial_telemetry() must return a formsim.Command",
                      summary(out)["failure_reason"])

    def test_battery_one_seed(self):
        if not has_controller_flag("battery"):
            self.skipTest("formsim battery has no --controller")
        out = os.path.join(self.dir, "battery")
        r = formsim("battery", FOLLOW_N2, "--seeds", "1", "--controller", f"2=python:{FOLLOWER}",
                    "--out", out, "--no-report", "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        s = summary(os.path.join(out, "runs", "follow-n2", "seed-1"))
        self.assertTrue(s["success"], s.get("failure_reason"))

    def test_sweep(self):
        if not has_controller_flag("sweep"):
            self.skipTest("formsim sweep has no --controller")
        spec = self.write("sweep.yaml", f"""\
            name: python-noise
            worlds: [{FOLLOW_N2}]
            seeds: 1
            factors:
              camera.effects.read_noise_dn: [0, 10]
            """)
        out = os.path.join(self.dir, "sweep")
        r = formsim("sweep", spec, "--controller", f"2=python:{FOLLOWER}", "--out", out,
                    "--no-report", "-q")
        self.assertEqual(r.returncode, 0, r.stderr)
        summaries = [os.path.join(root, "summary.json") for root, _, files in os.walk(out)
                     if "summary.json" in files]
        self.assertEqual(len(summaries), 2)


if __name__ == "__main__":
    if not has_controller_flag("run"):
        print("formsim run has no --controller flag yet: skipped")
        sys.exit(77)
    unittest.main()
