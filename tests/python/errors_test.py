"""Errors reach Python as formsim.InputError (bad input, every problem with its location) and
formsim.Error; a Python controller that raises fails the trial with its exception and line."""
import os
import re
import tempfile
import unittest

import formsim
from support import FOLLOW_N2, SOURCE_DIR


class Boom:
    def __init__(self):
        self.ticks = 0

    def step(self, obs):
        self.ticks += 1
        if self.ticks == 5:
            raise ValueError("boom at tick 5")  # BOOM_LINE
        return formsim.Command()


class WrongType:
    def step(self, obs):
        return (0.1, 0.0)


def line_of(marker):
    with open(__file__) as f:
        return next(i for i, line in enumerate(f, 1) if marker in line and "def " not in line)


class ErrorsTest(unittest.TestCase):
    def test_missing_world(self):
        with self.assertRaises(formsim.InputError) as e:
            formsim.Trial("/nonexistent/world.yaml")
        self.assertIn("/nonexistent/world.yaml", str(e.exception))
        self.assertIsInstance(e.exception, formsim.Error)

    def test_bad_world_lists_every_problem(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "bad.yaml")
            with open(FOLLOW_N2) as f:
                text = f.read()
            text = text.replace("../models/", os.path.join(SOURCE_DIR, "models") + "/")
            text = text.replace("physics: {step_hz: 240}", "physics: {step_hz: -5}")
            text = text.replace("d_desired_m: 0.7", "d_desired_m: fast")
            with open(path, "w") as f:
                f.write(text)
            with self.assertRaises(formsim.InputError) as e:
                formsim.Trial(path)
        located = re.compile(r".*bad\.yaml:\d+:\d+: error:")
        lines = [line for line in str(e.exception).splitlines() if located.match(line)]
        self.assertEqual(len(lines), 2, str(e.exception))

    def test_bad_override(self):
        with self.assertRaises(formsim.InputError) as e:
            formsim.Trial(FOLLOW_N2, overrides={"controller.lookahead_slowdown": 2})
        self.assertIn("--set controller.lookahead_slowdown=2: error:", str(e.exception))
        with self.assertRaises(formsim.InputError):
            formsim.Trial(FOLLOW_N2, overrides={"camera.no_such_key": True})

    def test_unknown_robot(self):
        trial = formsim.Trial(FOLLOW_N2)
        trial.reset()
        with self.assertRaises(formsim.Error):
            trial.ground_truth(99)
        with self.assertRaises(formsim.Error):
            trial.step({99: formsim.Command()})

    def test_python_controller_raising_fails_the_trial(self):
        trial = formsim.Trial(FOLLOW_N2)
        trial.set_controller(2, Boom())
        trial.reset()
        while not trial.done:
            trial.step()
        self.assertTrue(trial.failed)
        reason = trial.summary()["failure_reason"]
        self.assertIn("ValueError: boom at tick 5", reason)
        self.assertIn(f"errors_test.py:{line_of('BOOM_LINE')}", reason)
        self.assertLess(trial.time, 1.0)

    def test_python_controller_returning_no_command(self):
        trial = formsim.Trial(FOLLOW_N2)
        trial.set_controller(2, WrongType())
        trial.reset()
        while not trial.done:
            trial.step()
        self.assertTrue(trial.failed)
        self.assertIn("must return a formsim.Command, not tuple", trial.summary()["failure_reason"])

    def test_override_values(self):
        self.assertEqual(
            formsim.override_strings({"a.b": True, "c": False, "n": 3, "x": 0.25, "s": "line",
                                      "l": [0, 45.5, "q"], "e": []}),
            ["a.b=true", "c=false", "n=3", "x=0.25", "s=line", "l=[0, 45.5, q]", "e=[]"])
        self.assertEqual(formsim.override_strings(["camera.rate_hz=5"]), ["camera.rate_hz=5"])
        with self.assertRaises(TypeError):
            formsim.override_strings({"k": object()})


if __name__ == "__main__":
    unittest.main()
