"""The Python followers (examples/python) hold the friend at 0.7 m +-10 % and the camangle in
follow-n2 with vision, within the world's 30 s, at camangle 0 and +-45 deg."""
import math
import unittest

import support  # noqa: F401  (first: it makes examples/python importable)
import formsim
from centre_follower import CentreFollower
from own_detector import OwnDetectorFollower
from support import FOLLOW_N2, camangle_overrides, link

SETTLED_S = 20.0  # from here to the end (30 s) every tick must be in place


def run(controller, camangle_deg, seed=1):
    trial = formsim.Trial(FOLLOW_N2, seed=seed, overrides=camangle_overrides(camangle_deg))
    trial.set_controller(2, controller)
    trial.reset()
    links = []
    while not trial.done:
        trial.step()
        if trial.time >= SETTLED_S and 1 in trial.robot_ids:
            links.append(link(trial))
    return trial, links


class FollowerTest(unittest.TestCase):
    def check(self, controller, camangle_deg):
        trial, links = run(controller, camangle_deg)
        self.assertFalse(trial.failed, trial.summary().get("failure_reason"))
        self.assertLessEqual(trial.time, 30.0 + 1e-9)
        self.assertGreater(len(links), 10)
        # What the Python controller reported with its Command.
        self.assertEqual(trial.telemetry(2).friend_id, 1)
        self.assertAlmostEqual(trial.telemetry(2).camangle, math.radians(camangle_deg))
        for distance_m, bearing_rad in links:
            self.assertAlmostEqual(distance_m, 0.7, delta=0.07)
            self.assertLess(abs(math.degrees(bearing_rad) - camangle_deg), 10.0)

    def test_centred_at_0(self):
        self.check(CentreFollower(2, camangle_deg=0), 0)

    def test_centred_at_45(self):
        self.check(CentreFollower(2, camangle_deg=45), 45)

    def test_centred_at_minus_45(self):
        self.check(CentreFollower(2, camangle_deg=-45), -45)

    def test_own_detector_at_0(self):
        self.check(OwnDetectorFollower(2, camangle_deg=0), 0)


if __name__ == "__main__":
    unittest.main()
