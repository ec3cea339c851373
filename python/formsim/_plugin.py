"""How the Python bridge (libformsim_python_bridge.so) turns `--controller ID=python:FILE.py`
into a controller object: load FILE once, pick its class, build it from the plugin params."""
import importlib.util
import inspect
import os
import re
import sys
import traceback

_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))

_modules = {}  # by real path: robots naming one file share its module, not their instances


def _load_module(path):
    path = os.path.realpath(path)
    if path in _modules:
        return _modules[path]
    if not os.path.isfile(path):
        raise FileNotFoundError(f"no Python file {path}")
    stem = re.sub(r"\W", "_", os.path.splitext(os.path.basename(path))[0])
    name = f"formsim_user_{stem}_{len(_modules)}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    # As when it runs as a script: its own folder is importable.
    folder = os.path.dirname(path)
    if folder not in sys.path:
        sys.path.insert(0, folder)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    _modules[path] = module
    return module


def _pick_class(module, class_name, path):
    if class_name is not None:
        cls = getattr(module, class_name, None)
        if not inspect.isclass(cls) or not callable(getattr(cls, "step", None)):
            raise ValueError(f"{path} has no class {class_name} with a step method")
        return cls
    candidates = [
        v
        for v in vars(module).values()
        if inspect.isclass(v)
        and v.__module__ == module.__name__
        and callable(getattr(v, "step", None))
    ]
    if len(candidates) != 1:
        names = ", ".join(c.__name__ for c in candidates) or "none"
        raise ValueError(
            f"{path} must define exactly one class with a step method, or name one with the param "
            f"class=NAME (found: {names})"
        )
    return candidates[0]


def _convert(text, annotation, default):
    kind = annotation if annotation is not inspect.Parameter.empty else type(default)
    if kind is bool:
        if text.lower() in ("true", "1", "yes", "on"):
            return True
        if text.lower() in ("false", "0", "no", "off"):
            return False
        raise ValueError(f"expected a bool, got {text!r}")
    if kind in (int, float):
        return kind(text)
    return text


def _init_kwargs(cls, robot_id, params):
    """Keyword args for cls(...): each param by name (converted to int, float or bool when the
    parameter's annotation or default is one), or all of them as `params` (a dict of strings)
    when __init__ takes `params`; `robot_id` when __init__ takes it."""
    signature = inspect.signature(cls)
    accepted = signature.parameters
    takes_any = any(p.kind is inspect.Parameter.VAR_KEYWORD for p in accepted.values())
    kwargs = {}
    if "robot_id" in accepted:
        kwargs["robot_id"] = robot_id
    if "params" in accepted and not any(key == "params" for key, _ in params):
        kwargs["params"] = dict(params)
        return kwargs
    for key, value in params:
        if key in accepted:
            p = accepted[key]
            try:
                kwargs[key] = _convert(value, p.annotation, p.default)
            except ValueError as e:
                raise ValueError(f"param {key}={value}: {e}") from None
        elif takes_any:
            kwargs[key] = value
        else:
            names = ", ".join(n for n in accepted if n != "robot_id") or "none"
            raise TypeError(f"{cls.__name__} takes no param {key!r} (its __init__ takes: {names})")
    return kwargs


def load_controller(path, robot_id, params, class_name=None):
    """The controller object for robot `robot_id`: params is [(key, value)] in the user's order."""
    cls = _pick_class(_load_module(path), class_name, path)
    return cls(**_init_kwargs(cls, robot_id, list(params)))


def flush_output():
    # The embedded interpreter is never finalised: what was printed must be flushed by hand.
    for stream in (sys.stdout, sys.stderr):
        if stream is not None:
            stream.flush()


def describe(exc, tb=None):
    """One line for a Python exception: "ValueError: message (file.py:12)", at the deepest frame
    outside this package (the user's code); no location for this package's own complaints."""
    text = f"{type(exc).__name__}: {exc}" if str(exc) else type(exc).__name__
    if isinstance(exc, SyntaxError) and exc.filename:
        return f"{type(exc).__name__}: {exc.msg} ({exc.filename}:{exc.lineno})"
    frames = [f for f in traceback.extract_tb(tb or exc.__traceback__)
              if not os.path.abspath(f.filename).startswith(_PACKAGE_DIR + os.sep)]
    return f"{text} ({frames[-1].filename}:{frames[-1].lineno})" if frames else text
