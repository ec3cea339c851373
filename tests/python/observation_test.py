"""Observation from Python: the image is the delivered frame without a copy (a read-only strided
view whose base keeps the frame alive), byte-equal to what the robot's detector was handed and
the same for the same seed; the other sensors arrive as their C++ values."""
import os
import unittest

import cv2
import numpy as np

import formsim
from support import FOLLOW_N2, SOURCE_DIR


def first_frame(trial, robot_id=2, max_ticks=50):
    obs = trial.reset()
    for _ in range(max_ticks):
        if obs[robot_id].image is not None:
            return obs
        obs = trial.step()
    raise AssertionError("no frame delivered")


class RecordingDetector:
    """Finds nothing; keeps a copy of every frame it is handed."""

    def __init__(self):
        self.frames = []
        self.targets = []

    def detect(self, image, targets):
        self.frames.append(image.copy())
        self.targets.append([(t.id, t.hue_deg, t.lower_hue_deg) for t in targets])
        return []


class HsvDetector:
    """The markers by their hue (OpenCV), as formsim.Blob: the built-in controller follows on
    them."""

    def detect(self, image, targets):
        hsv = cv2.cvtColor(image, cv2.COLOR_RGB2HSV)
        blobs = []
        for t in targets:
            hue = t.hue_deg / 2  # OpenCV's hue is 0-180
            mask = cv2.inRange(hsv, (max(hue - 6, 0), 120, 60), (min(hue + 6, 179), 255, 255))
            n, _, stats, centroids = cv2.connectedComponentsWithStats(mask)
            if n < 2:
                continue
            i = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
            x, y, w, h, area = (int(v) for v in stats[i])
            blobs.append(formsim.Blob(t.id, centroids[i][0] + 0.5, centroids[i][1] + 0.5,
                                      float(area), (x, y, x + w, y + h)))
        return blobs


class ObservationTest(unittest.TestCase):
    def test_image_is_a_zero_copy_view_that_outlives_the_tick(self):
        trial = formsim.Trial(FOLLOW_N2, seed=1)
        obs = first_frame(trial)[2]
        image, rgba = obs.image, obs.image_rgba
        k = obs.intrinsics
        self.assertEqual(image.shape, (k.height, k.width, 3))
        self.assertEqual(rgba.shape, (k.height, k.width, 4))
        self.assertEqual(image.dtype, np.uint8)
        self.assertEqual(image.strides[1:], (4, 1))
        self.assertTrue(np.shares_memory(image, rgba))
        self.assertEqual(image.__array_interface__["data"][0],
                         rgba.__array_interface__["data"][0])
        self.assertFalse(image.flags.writeable)
        with self.assertRaises(ValueError):
            image[0, 0, 0] = 1
        np.testing.assert_array_equal(image, rgba[..., :3])
        kept = image.copy()
        del obs, rgba
        for _ in range(20):
            newer = trial.step()[2]
        # The frame we hold is unchanged (its owner lives in the array's base) while the robot's
        # newer frames show it moved.
        np.testing.assert_array_equal(image, kept)
        self.assertEqual(type(image.base).__name__, "PyCapsule")  # holds the frame's owner
        self.assertFalse(np.array_equal(newer.image, kept))
        self.assertFalse(np.shares_memory(newer.image, image))

    def test_same_seed_same_frames(self):
        frames = []
        for _ in range(2):
            trial = formsim.Trial(FOLLOW_N2, seed=4)
            first_frame(trial)
            for _ in range(15):
                obs = trial.step()
            frames.append((obs[2].image_t, obs[2].image_rgba.copy()))
            del trial
        self.assertEqual(frames[0][0], frames[1][0])
        np.testing.assert_array_equal(frames[0][1], frames[1][1])

    def test_detector_gets_the_bytes_the_controller_sees(self):
        trial = formsim.Trial(FOLLOW_N2, seed=2)
        detector = RecordingDetector()
        trial.set_detector(2, detector)
        obs = trial.reset()
        compared = 0
        for _ in range(40):
            if obs[2].camera_fresh:
                # The frame delivered since the last tick is the last one the detector saw.
                np.testing.assert_array_equal(obs[2].image, detector.frames[-1])
                compared += 1
            obs = trial.step()
        self.assertGreater(compared, 10)
        self.assertGreater(len(detector.frames), 10)

    def test_two_band_targets_carry_both_hues(self):
        for bands in (1, 2):
            trial = formsim.Trial(FOLLOW_N2, seed=1, overrides={"appearance.marker.bands": bands})
            detector = RecordingDetector()
            trial.set_detector(2, detector)
            first_frame(trial)
            for _ in range(10):
                trial.step()
            friend, upper, lower = next(t for t in detector.targets if t)[0]
            self.assertEqual(friend, 1)
            if bands == 1:
                self.assertIsNone(lower)
            else:
                self.assertIsInstance(lower, float)
                self.assertNotEqual(upper, lower)

    def test_python_detector_feeds_the_controller(self):
        trial = formsim.Trial(FOLLOW_N2, seed=1)
        trial.set_detector(2, HsvDetector())
        obs = trial.reset()
        seen = 0
        while not trial.done:
            seen += any(b.color_id == 1 for b in obs[2].blobs)
            obs = trial.step()
        self.assertFalse(trial.failed)
        self.assertGreater(seen, 100)
        self.assertTrue(trial.summary()["success"])

    def test_sensors(self):
        trial = formsim.Trial(FOLLOW_N2, seed=1)
        obs = first_frame(trial)
        self.assertEqual(sorted(obs), [1, 2])
        o = obs[2]
        self.assertEqual(o.robot_id, 2)
        self.assertIsInstance(o.laser, np.ndarray)
        self.assertEqual(o.laser.dtype, np.float64)
        self.assertEqual(len(o.laser), 181)
        self.assertTrue(np.all(o.laser <= o.laser_range_max + 1e-9))
        self.assertGreater(o.laser_fov, 3.0)
        self.assertEqual(len(o.sonar), 8)
        self.assertGreater(o.intrinsics.fx, 0)
        self.assertEqual((o.intrinsics.width, o.intrinsics.height), o.image.shape[1::-1])
        self.assertLessEqual(o.image_t, o.t)
        self.assertIsInstance(o.odometry.x, float)
        self.assertIsInstance(o.inbox.heartbeats, list)
        self.assertIsNone(o.orders.switch_to)
        self.assertEqual(trial.robot_ids, [1, 2])
        truth = trial.ground_truth(2)
        self.assertTrue(truth.alive)
        self.assertEqual(truth.friend_id, 1)

    def test_obstacle_messages_reach_the_inbox(self):
        # The column at wall1 with radio.obstacle_broadcast: the conductor meets the wall and
        # says so; the others hear its id and which way it turns.
        world = os.path.join(SOURCE_DIR, "worlds", "paper", "t5-column-wall1-n4.yaml")
        trial = formsim.Trial(world, seed=1, overrides={"radio.obstacle_broadcast": True})
        obs = trial.reset()
        heard = []
        while not trial.done and not heard:
            for o in obs.values():
                heard += o.inbox.obstacles
            obs = trial.step({})
        self.assertTrue(heard)
        self.assertIsInstance(heard[0], formsim.ObstacleMessage)
        self.assertIn(heard[0].from_id, trial.robot_ids)
        self.assertIn(heard[0].turn_sign, (-1, 0, 1))
        quiet = formsim.Trial(world, seed=1)  # off: the paper's protocol
        obs = quiet.reset()
        for _ in range(300):
            self.assertFalse(any(o.inbox.obstacles for o in obs.values()))
            obs = quiet.step({})

    def test_reset_rebuilds_the_same_trial(self):
        trial = formsim.Trial(FOLLOW_N2, seed=5)
        start = trial.reset()
        t0, x0 = start[2].t, trial.ground_truth(2).x
        for _ in range(10):
            trial.step({2: formsim.Command(tspeed=0.3)})
        self.assertNotEqual(trial.ground_truth(2).x, x0)
        again = trial.reset()
        self.assertEqual(again[2].t, t0)
        self.assertEqual(trial.ground_truth(2).x, x0)

    def test_initial_telemetry_names_the_first_frames_markers(self):
        class Watcher:
            def __init__(self, initial):
                if initial:
                    self.initial_telemetry = lambda: formsim.Command(watch=[1], friend_id=1)

            def step(self, obs):
                return formsim.Command(watch=[1], friend_id=1)

        for initial, first_ids in ((True, [1]), (False, [])):
            trial = formsim.Trial(FOLLOW_N2, seed=1)
            detector = RecordingDetector()
            trial.set_controller(2, Watcher(initial))
            trial.set_detector(2, detector)
            trial.reset()  # the first frame is taken before any step()
            self.assertEqual([i for i, _, _ in detector.targets[0]], first_ids)
            self.assertEqual(trial.telemetry(2).friend_id, 1 if initial else -1)

    def test_commands_drive_the_robot(self):
        trial = formsim.Trial(FOLLOW_N2, seed=1)
        trial.reset()
        x0 = trial.ground_truth(2).x
        yaw0 = trial.ground_truth(2).yaw
        for _ in range(20):
            obs = trial.step({2: formsim.Command(tspeed=0.0, rspeed=0.5, pan=0.3)})
        self.assertAlmostEqual(trial.ground_truth(2).x, x0, delta=0.02)
        self.assertGreater(trial.ground_truth(2).yaw - yaw0, 0.5)
        self.assertAlmostEqual(obs[2].pan, 0.3, delta=0.02)


if __name__ == "__main__":
    unittest.main()
