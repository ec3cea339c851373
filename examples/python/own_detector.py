"""The centre follower on its own marker detector: an OpenCV HSV threshold on the raw frame
(obs.image) for the friend's hue, instead of formsim's blobs.
  python3 examples/python/own_detector.py worlds/follow-n2.yaml [camangle_deg]
  formsim run worlds/follow-n2.yaml --controller 2=python:examples/python/own_detector.py"""
import sys

import cv2
import numpy as np

import formsim
import centre_follower
from centre_follower import CentreFollower


def marker_hue_deg(robot_id):
    # formsim's palette (src/model/marker_color.cc): ten hues 30 deg apart in [45, 315], and
    # consecutive ids 90 deg apart.
    return 45.0 + 30.0 * ((3 * ((robot_id - 1) % 10)) % 10)


class OwnDetectorFollower(CentreFollower):
    def __init__(self, robot_id, camangle_deg: float = 0.0, d_m: float = 0.7, friend: int = 0,
                 hue_tolerance_deg: float = 12.0):
        super().__init__(robot_id, camangle_deg, d_m, friend)
        hue = marker_hue_deg(self.friend) / 2  # OpenCV's hue is 0-180
        tol = hue_tolerance_deg / 2
        self.lower = np.array([max(hue - tol, 0), 120, 60], np.uint8)
        self.upper = np.array([min(hue + tol, 179), 255, 255], np.uint8)

    def friend_fix(self, obs):
        if obs.image is None:
            return None
        # cvtColor reads the strided (H, W, 3) view of the RGBA frame; its output is our own.
        mask = cv2.inRange(cv2.cvtColor(obs.image, cv2.COLOR_RGB2HSV), self.lower, self.upper)
        n, _, stats, centroids = cv2.connectedComponentsWithStats(mask)
        if n < 2:
            return None
        best = 1 + int(np.argmax(stats[1:, cv2.CC_STAT_AREA]))
        if stats[best, cv2.CC_STAT_AREA] < 6:
            return None
        # Pixel centres at +0.5, as formsim's blobs.
        return centroids[best][0] + 0.5, float(stats[best, cv2.CC_STAT_WIDTH])


if __name__ == "__main__":
    sys.exit(centre_follower.main(OwnDetectorFollower))
