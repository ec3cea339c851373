"""A trial driven by a Python controller is deterministic: the same seed writes the same bytes."""
import filecmp
import os
import tempfile
import unittest

import support  # noqa: F401  (first: it makes examples/python importable)
import formsim
from centre_follower import CentreFollower
from support import FOLLOW_N2, camangle_overrides


class DeterminismTest(unittest.TestCase):
    def test_same_seed_same_outputs(self):
        with tempfile.TemporaryDirectory() as d:
            dirs = []
            for run in range(2):
                trial = formsim.Trial(FOLLOW_N2, seed=3, overrides=camangle_overrides(45))
                trial.set_controller(2, CentreFollower(2, camangle_deg=45))
                trial.run()
                out = os.path.join(d, f"run{run}")
                os.makedirs(out)
                trial.write_outputs(out)
                dirs.append(out)
                del trial
            for name in ("trajectory.csv", "formation.csv", "links.csv", "perception.csv"):
                self.assertTrue(filecmp.cmp(os.path.join(dirs[0], name),
                                            os.path.join(dirs[1], name), shallow=False), name)
            with open(os.path.join(dirs[0], "trajectory.csv")) as f:
                rows = f.read().splitlines()
            # The Python controller's telemetry reaches the trajectory (friend column).
            cells = [r.split(",") for r in rows[1:]]
            self.assertTrue(any(c[1] == "2" and c[7] == "1" for c in cells))


if __name__ == "__main__":
    unittest.main()
