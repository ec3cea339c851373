"""formsim from Python: step a trial, drive robots with Python controllers and detectors.

    import formsim
    trial = formsim.Trial("worlds/follow-n2.yaml", seed=1)
    obs = trial.reset()
    while not trial.done:
        obs = trial.step({2: formsim.Command(tspeed=0.2)})
    print(trial.summary())

See docs/python.md.
"""
from formsim._formsim import (
    Blob,
    ColorTarget,
    Command,
    ConductorMessage,
    Error,
    GroundTruth,
    Inbox,
    InputError,
    Intrinsics,
    Observation,
    ObstacleMessage,
    Orders,
    Pose2,
    Telemetry,
)
from formsim.trial import Trial, override_strings

__all__ = [
    "Blob",
    "ColorTarget",
    "Command",
    "ConductorMessage",
    "Error",
    "GroundTruth",
    "Inbox",
    "InputError",
    "Intrinsics",
    "Observation",
    "ObstacleMessage",
    "Orders",
    "Pose2",
    "Telemetry",
    "Trial",
    "override_strings",
]
