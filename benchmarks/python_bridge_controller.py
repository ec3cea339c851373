"""Controllers for python_bridge_bench: the bridge's per-call cost with nothing to do, and with
what a follower reads (the zero-copy image, its blobs and the laser)."""
import formsim

COMMAND = formsim.Command(tspeed=0.1, watch=[1])


class Idle:
    def step(self, obs):
        return COMMAND


class Reader:
    def step(self, obs):
        image = obs.image
        blobs = obs.blobs
        laser = obs.laser
        return formsim.Command(tspeed=float(laser[90]) * 0.1, rspeed=blobs[0].cx * 1e-3,
                               pan=float(image[60, 80, 1]) * 1e-3, watch=[1], friend_id=1)
