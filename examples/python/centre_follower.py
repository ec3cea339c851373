"""A follower in Python: the pan keeps the friend's marker centred; the laser's range along it
places the friend, and the robot drives to where it sees the friend at `camangle_deg`, `d_m` away.
  python3 examples/python/centre_follower.py worlds/follow-n2.yaml [camangle_deg]
  formsim run worlds/follow-n2.yaml --controller 2=python:examples/python/centre_follower.py"""
import math
import sys

import formsim



class CentreFollower:
    def __init__(self, robot_id, camangle_deg: float = 0.0, d_m: float = 0.7, friend: int = 0):
        self.friend = friend or robot_id - 1
        self.camangle = math.radians(camangle_deg)
        self.d, self.integral, self.sweep = d_m, 0.0, 1.6

    def friend_fix(self, obs):
        """The friend marker's (centroid column, width) in pixels, or None."""
        blob = next((b for b in obs.blobs if b.color_id == self.friend), None)
        return None if blob is None else (blob.cx, blob.bbox[2] - blob.bbox[0])

    def step(self, obs):
        fix, k = self.friend_fix(obs), obs.intrinsics
        telemetry = dict(watch=[self.friend], friend_id=self.friend, camangle=self.camangle)
        if fix is None:  # sweep the pan side to side until the marker shows up
            if abs(obs.pan - self.sweep) < 0.05:
                self.sweep = -self.sweep
            return formsim.Command(pan=self.sweep, **telemetry)
        bearing = obs.pan + math.atan2(k.cx - fix[0], k.fx)  # of the marker, from the camera
        half = math.atan2(fix[1] / 2 + 2, k.fx)  # laser beams within the marker's width
        n = len(obs.laser)
        beams = [obs.laser[i] for i in range(n)
                 if abs(-obs.laser_fov / 2 + i * obs.laser_fov / (n - 1) - bearing) <= half]
        g = obs.geometry  # the laser sees the friend's rear; its B origin is further on
        r = min(beams, default=math.inf) + g.chassis_half_length - g.chassis_center_x
        if math.isinf(r):  # out of laser range: the marker's width tells
            r = 0.06 / math.sin(max(half, 1e-3))
        x, y = g.laser_mount_x + r * math.cos(bearing), r * math.sin(bearing)  # the friend in B
        # The spot at camangle and d from the friend, taking our heading as the formation's.
        ex = x - self.d * math.cos(self.camangle)
        ey = y - self.d * math.sin(self.camangle)
        self.integral = min(max(self.integral + 0.03 * ex, -0.3), 0.5)
        tspeed = min(max(1.0 * ex + self.integral, -0.3), 0.6)
        rspeed = min(max(2.0 * math.atan2(ey, 0.5), -0.8), 0.8)
        return formsim.Command(tspeed=tspeed, rspeed=rspeed, pan=bearing, **telemetry)


def main(controller_class):
    """Runs world (argv[1]) at camangle (argv[2], degrees) with robot 2 on controller_class."""
    world = sys.argv[1] if len(sys.argv) > 1 else "worlds/follow-n2.yaml"
    camangle = float(sys.argv[2]) if len(sys.argv) > 2 else 0.0
    trial = formsim.Trial(world, seed=1,
                          overrides={"formation.custom.0.right_camangles_deg": [camangle]})
    trial.set_controller(2, controller_class(2, camangle_deg=camangle))
    summary = trial.run()
    me, friend = trial.ground_truth(2), trial.ground_truth(1)
    print(f"distance {math.hypot(me.x - friend.x, me.y - friend.y):.3f} m, "
          f"success {summary['success']}, failure {summary.get('failure_reason')}")
    return 0 if summary["success"] else 1


if __name__ == "__main__":
    sys.exit(main(CentreFollower))
