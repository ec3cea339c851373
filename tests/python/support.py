"""What the Python tests share: where the sources are, the follow-n2 world, geometry."""
import math
import os
import sys

SOURCE_DIR = os.environ.get("FORMSIM_SOURCE_DIR",
                            os.path.dirname(os.path.dirname(os.path.dirname(__file__))))
FOLLOW_N2 = os.path.join(SOURCE_DIR, "worlds", "follow-n2.yaml")
EXAMPLES = os.path.join(SOURCE_DIR, "examples", "python")
if EXAMPLES not in sys.path:
    sys.path.insert(0, EXAMPLES)


def camangle_overrides(camangle_deg):
    return {"formation.custom.0.right_camangles_deg": [camangle_deg]}


def link(trial, follower=2, friend=1):
    """Distance (m) from follower to friend and the friend's bearing from the follower in the
    friend's heading (rad): what Definition 1 judges."""
    me, fr = trial.ground_truth(follower), trial.ground_truth(friend)
    dx, dy = fr.x - me.x, fr.y - me.y
    bearing = math.atan2(dy, dx) - fr.yaw
    return math.hypot(dx, dy), math.atan2(math.sin(bearing), math.cos(bearing))
