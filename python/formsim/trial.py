"""formsim.Trial: one trial of a world, stepped from Python (over the C++ formsim::Trial)."""
import json
import os

from formsim import _formsim


def _yaml_value(value):
    # bool before int: True is an int in Python.
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_yaml_value(v) for v in value) + "]"
    raise TypeError(f"override value {value!r}: expected bool, number, str or list")


def override_strings(overrides):
    """The `dotted.key=value` strings of a dict (or an iterable of such strings) of overrides."""
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{key}={_yaml_value(value)}" for key, value in overrides.items()]
    return [str(o) for o in overrides]


class Trial:
    """One trial of a world file: `seed`, `overrides` ({"dotted.key": value}, as --set) and an
    optional `video` MP4 path. Single-threaded: use it from the thread that made it."""

    def __init__(self, world, seed=1, overrides=None, video=None, egl="auto"):
        self._args = (
            os.fspath(world),
            int(seed),
            override_strings(overrides),
            None if video is None else os.fspath(video),
            egl,
        )
        self._controllers = {}
        self._detectors = {}
        self._trial = _formsim._Trial(*self._args)
        self._started = False

    def reset(self):
        """The observations {robot_id: Observation} at the first control tick. On a trial that
        has stepped, rebuilds it from the same world, seed and overrides (and the controllers and
        detectors set on it)."""
        if self._started:
            self._trial = None  # the old trial's EGL context goes before the new one starts
            self._trial = _formsim._Trial(*self._args)
            for robot_id, obj in self._controllers.items():
                self._trial.set_controller(robot_id, obj)
            for robot_id, obj in self._detectors.items():
                self._trial.set_detector(robot_id, obj)
            self._started = False
        return self._trial.observations()

    def observations(self):
        """The observations of the current control tick."""
        return self._trial.observations()

    def step(self, commands=None):
        """Finishes this control tick (robots in `commands`, {id: Command}, take theirs; the
        others ask their controller) and returns the next tick's observations ({} once done).
        Telemetry fields of these commands are not recorded: only a controller reports them."""
        self._started = True
        self._trial.step(commands or {})
        if self._trial.done:
            return {}
        return self._trial.observations()

    def run(self):
        """Steps to the end with every robot's controller; returns summary()."""
        self._started = True
        while not self._trial.done:
            self._trial.observations()
            self._trial.step({})
        return self.summary()

    def set_controller(self, robot_id, controller):
        """Drives `robot_id` with `controller.step(obs) -> Command`, called from inside step()."""
        self._trial.set_controller(robot_id, controller)
        self._controllers[robot_id] = controller

    def set_detector(self, robot_id, detector):
        """Finds `robot_id`'s markers with `detector.detect(image, targets) -> [Blob]`: image the
        (H, W, 3) view of the delivered frame (valid during the call), targets [ColorTarget]."""
        self._trial.set_detector(robot_id, detector)
        self._detectors[robot_id] = detector

    @property
    def done(self):
        return self._trial.done

    @property
    def failed(self):
        return self._trial.failed

    @property
    def time(self):
        """Simulated seconds."""
        return self._trial.time

    @property
    def robot_ids(self):
        """The live robots, ascending."""
        return self._trial.robot_ids

    def ground_truth(self, robot_id):
        return self._trial.ground_truth(robot_id)

    def telemetry(self, robot_id):
        return self._trial.telemetry(robot_id)

    def summary_json(self):
        return self._trial.summary_json()

    def summary(self):
        """summary.json's content as a dict."""
        return json.loads(self._trial.summary_json())

    def write_outputs(self, directory):
        """Writes summary.json, trajectory.csv, ... into `directory`, as `formsim run --out`."""
        self._trial.write_outputs(os.fspath(directory))
