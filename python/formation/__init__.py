"""The formation testbed from Python: scenes, runs, comparisons and sweeps, results as NumPy
arrays and pandas DataFrames, over the same C++ library as the ``formation`` command.

    import formation
    scene = formation.load_scene("scenes/paper_square_limited.yaml")
    scene = scene.with_set({"controller.k": 6})
    run = formation.run(scene, backend="bullet")      # in memory: nothing written
    run.status, run.summary["robots"][1]["final_error"]
    run.trajectory                                    # DataFrame of trajectory.csv's columns
    cmp = formation.compare(scene)                    # .ideal, .bullet, .deviation, .differences
    results = formation.sweep("sweeps/disturbance_robustness.yaml", jobs=2)

Laws of your own (docs/laws.md): a class with ``compute(self, t, level)`` returning
``(v_cmd, theta_cmd)`` arrays for the robots of one dependency level, given to a run by name
and chosen in the scene with ``controller: {law: my_law}``:

    run = formation.run(scene, laws={"my_law": MyLaw()})
    sim = formation.Simulation(scene, laws={"my_law": MyLaw()})   # step by step
    sim.step(10, commands={"f2": (0.5, 0.1)}); sim.state; sim.close()

Bad input raises InputError (a ValueError) with the command line's message; a run that goes
unstable is a status ("unstable"), not an exception. Runs release the GIL (run several in a
ThreadPoolExecutor) and Ctrl-C stops them with KeyboardInterrupt.
"""
import io
import json
import numbers
import os
import tempfile

from . import _core
from ._core import InputError

__all__ = ["InputError", "Scene", "Run", "Comparison", "Simulation", "load_scene", "run",
           "compare", "sweep", "load_plugin", "law_names", "identify"]

try:
    import pandas as _pandas
except ImportError:  # a dict of NumPy arrays instead
    _pandas = None

_TRAJECTORY_COLUMNS = ["t", "robot", "x", "y", "v", "theta", "v_cmd", "theta_cmd", "x_ref",
                       "y_ref", "e_x", "e_y", "distance", "angle"]


def _yaml_value(value):
    """A Python value as YAML text (JSON is YAML), the way --set reads its values."""
    if isinstance(value, str):
        return value
    return json.dumps(value)


class Scene:
    """A parsed, validated scene: its YAML text, where it came from, and the key changes made to
    it (the ``--set`` of the command line). Immutable: with_set returns a new Scene."""

    def __init__(self, core, text, source, settings):
        self._core, self._text, self._source, self._settings = core, text, source, settings

    @property
    def name(self):
        return self._core.name

    @property
    def robots(self):
        """Robot names, leader first, in dependency order."""
        return list(self._core.robots)

    @property
    def warnings(self):
        return list(self._core.warnings)

    @property
    def model_path(self):
        """The folders its URDF robots' package://NAME/ meshes are looked for in."""
        return list(self._core.model_path)

    @property
    def settings(self):
        """The key changes made to the file, as ``KEY=VALUE`` strings."""
        return list(self._settings)

    def with_set(self, changes):
        """A new Scene with keys changed, e.g. ``{"controller.k": 6, "followers[*].start.v": 0}``:
        the key paths and meaning of ``--set`` (values as YAML). Raises InputError."""
        settings = self._settings + [f"{key}={_yaml_value(value)}" for key, value in changes.items()]
        return _parse(self._text, self._source, settings, self._core.laws, self.model_path)

    def to_yaml(self):
        """The resolved scene (every default written out), as a run writes scene.yaml."""
        return self._core.resolved_yaml()

    def __repr__(self):
        return f"<formation.Scene {self.name!r}: {len(self.robots)} robots from {self._source}>"


def _parse(text, source, settings, laws, model_path):
    if source and os.path.isfile(source) and text is None:
        return Scene(_core.load_scene_file(source, settings, laws, model_path), None, source,
                     settings)
    return Scene(_core.parse_scene(text, source, settings, laws, model_path), text, source,
                 settings)


def _model_path(model_path):
    """The folders a URDF's package://NAME/ meshes are looked for in: ``model_path`` (a folder
    or a list of them), else FORMATION_MODEL_PATH's (colon-separated), as the command line's
    --model-path."""
    if model_path is None:
        return [folder for folder in os.environ.get("FORMATION_MODEL_PATH", "").split(":")
                if folder]
    if isinstance(model_path, (str, os.PathLike)):
        model_path = [model_path]
    for folder in model_path:
        _check_type("model_path", folder, (str, os.PathLike), "a folder path")
    return [os.fspath(folder) for folder in model_path]


_KEY_BOUND = 1e6  # a Python law's keys are within ±this unless it says otherwise


def _law_entries(laws):
    """Checks ``laws`` ({name: law object}) and returns each one's entry for the request's
    catalog: (name, description, keys, turn_rate), with the keys its class lists
    (``keys = {"gain": 1.0}`` or ``{"gain": (1.0, low, high)}``)."""
    if laws is None:
        return []
    _check_type("laws", laws, (dict,), "a dict of law name to law object")
    entries = []
    for name, law in laws.items():
        _check_type("laws key", name, (str,), "a law name")
        if not callable(getattr(law, "compute", None)):
            raise TypeError(f"laws[{name!r}]: {type(law).__name__} has no compute(t, level) "
                            f"method")
        keys = []
        for key, spec in dict(getattr(law, "keys", {}) or {}).items():
            given = spec if isinstance(spec, (tuple, list)) else (spec, -_KEY_BOUND, _KEY_BOUND)
            try:
                default, low, high = (float(number) for number in given)
            except (TypeError, ValueError):
                raise ValueError(f"laws[{name!r}].keys[{key!r}] = {spec!r}: expected a default "
                                 f"number, or (default, low, high) numbers") from None
            keys.append((str(key), default, low, high))
        output = getattr(law, "output", "heading")
        if output not in ("heading", "turn_rate"):
            raise ValueError(f"laws[{name!r}].output = {output!r}: expected \"heading\" "
                             f"(compute returns v_cmd, theta_cmd) or \"turn_rate\" (v_cmd, "
                             f"omega_cmd)")
        doc = (type(law).__doc__ or "").strip().splitlines()
        entries.append((name, doc[0] if doc else "a Python law", keys, output == "turn_rate"))
    return entries


def _laws(laws, plugins):
    """The request's laws: the built-in ones, those of ``plugins`` (paths) and ``laws``."""
    if plugins is None:
        plugins = []
    elif isinstance(plugins, (str, os.PathLike)):
        plugins = [plugins]
    for path in plugins:
        _check_type("plugins", path, (str, os.PathLike), "a shared library path")
    return _core.law_catalog([os.fspath(path) for path in plugins], _law_entries(laws))


def identify(model, backend="bullet", lambda_v=None, lambda_theta=None, model_path=None):
    """The paper's lag model as a robot realises it (`formation identify`): drives the robot of
    `model` (a model file or a URDF) alone through speed and heading steps on `backend` and fits
    first-order lags. Without lags, a physics robot is driven with lags climbing from 1/s until
    it no longer follows within 5 %; the ideal backend's robot has the lags given.

    Returns a dict: lambda_v, lambda_theta (fitted on the reference steps), request_v,
    request_theta (the lags they were realised at), v_max, omega_max (reached; inf on the ideal
    model), largest_speed_step, largest_heading_step (followed within 5 %), scene_block (a
    robot:/controller: block for a scene) and steps (each response: kind, size, the lags, the
    departures, t and body as NumPy arrays)."""
    if (lambda_v is None) != (lambda_theta is None):
        raise InputError("lambda_v and lambda_theta go together (or neither: a ladder of lags)")
    for name, value in (("lambda_v", lambda_v), ("lambda_theta", lambda_theta)):
        if value is not None and not value > 0:
            raise InputError(f"{name} = {value}: must be > 0")
    return _core.identify(os.fspath(model), backend, float(lambda_v or 0.0),
                          float(lambda_theta or 0.0), _model_path(model_path))


def law_names(laws=None, plugins=None):
    """Every law a scene may name in ``controller.law`` given these ``laws`` and ``plugins``
    (as run's): the built-in ones, then those."""
    return list(_laws(laws, plugins).names)


def load_plugin(path):
    """Loads a C++ plug-in law (a shared library made with FORMATION_REGISTER_LAW, the
    ``--plugin`` of the command line) and returns its law's name. Loading adds it to no call:
    pass ``plugins=[path]`` to the calls that use it."""
    _check_type("path", path, (str, os.PathLike), "a shared library path")
    return _core.load_plugin(os.fspath(path))


def load_scene(scene, settings=None, laws=None, plugins=None, model_path=None):
    """A Scene from a file path, a dict (a scene as YAML would give it) or YAML text. Raises
    InputError naming the file, line, key path and constraint, as the command line does.
    ``laws`` and ``plugins`` make the laws a scene names known (as run's); the Scene keeps
    them, and no other call knows them. ``model_path``: the folders a URDF robot's
    package://NAME/ meshes are looked for in (default: FORMATION_MODEL_PATH's). A Scene given
    is returned as it is (with ``settings`` applied)."""
    catalog = _laws(laws, plugins)
    model_path = _model_path(model_path)
    settings = [f"{k}={_yaml_value(v)}" for k, v in (settings or {}).items()]
    if isinstance(scene, Scene):
        return scene.with_set(dict(s.split("=", 1) for s in settings)) if settings else scene
    if isinstance(scene, dict):
        # Counted before the dict becomes text: writing 10^6 followers out takes seconds.
        followers = scene.get("followers")
        if hasattr(followers, "__len__") and len(followers) > _core.max_followers:
            raise InputError(f"<dict>: followers: lists {len(followers)} robots; at most "
                             f"{_core.max_followers} are supported")
        return _parse(json.dumps(scene, indent=1), "<dict>", settings, catalog, model_path)
    if isinstance(scene, (str, os.PathLike)) and os.path.isfile(scene):
        return _parse(None, os.fspath(scene), settings, catalog, model_path)
    if isinstance(scene, str) and ("\n" in scene or ":" in scene):
        return _parse(scene, "<text>", settings, catalog, model_path)
    if not isinstance(scene, (str, os.PathLike)):
        raise TypeError(f"scene: expected a Scene, a file path, a dict or YAML text, not "
                        f"{type(scene).__name__}")
    raise InputError(f"{os.fspath(scene)}: no such scene file")


def _check_type(name, value, types, expected):
    if not isinstance(value, types) or (isinstance(value, bool) and bool not in types):
        raise TypeError(f"{name}: expected {expected}, not {type(value).__name__}")


def _check_count(name, value, low, high):
    """An integer argument in [low, high]: TypeError for another type, ValueError outside."""
    _check_type(name, value, (numbers.Integral,), "an integer")
    if not low <= value <= high:
        raise ValueError(f"{name} = {value}: must be in [{low}, {high}]")


def _check_out(out):
    if out is not None:
        _check_type("out", out, (str, os.PathLike), "a directory path or None")
        if not os.fspath(out):
            raise ValueError("out = '': give a directory, or None to keep the run in memory")
    return os.fspath(out) if out else ""


def _table(columns, names=None):
    if _pandas is None:
        return columns
    frame = _pandas.DataFrame(columns, copy=False)
    if names is not None and "robot" in frame:
        frame["robot"] = _pandas.Categorical.from_codes(frame["robot"], categories=names)
    return frame


class Run:
    """One run: ``status`` ("ok", "unstable", "interrupted", "write_failed"), ``message``,
    ``summary`` (summary.json as a dict), ``timing`` (timing.json), ``trajectory`` (a DataFrame
    of trajectory.csv's columns, when logged), ``out`` (its directory, or None)."""

    def __init__(self, scene, backend, result, out):
        self.scene, self.backend, self.out = scene, backend, out
        self.status, self.message = result["status"], result["message"]
        self.summary = json.loads(result["summary_json"])
        self.timing = json.loads(result["timing_json"])
        self._columns = result.get("columns")
        self._logs = result.get("logs", {})
        self._trajectory = None

    @property
    def trajectory(self):
        """trajectory.csv's columns, one row per robot per logged sample (same numbers)."""
        if self._trajectory is None:
            if self._columns is None:
                if self.out is None:
                    raise ValueError("this run kept no trajectory")
                self._trajectory = _read_csv(os.path.join(self.out, "trajectory.csv"))
            else:
                self._trajectory = _table(self._columns, self.scene.robots)
        return self._trajectory

    @property
    def tracker(self):
        """tracker.csv's columns of a run on a physics backend (the tracker's lag model, wheel
        targets and speeds; same numbers as the file), as a DataFrame."""
        if "tracker" in self._logs:
            return _table(self._logs["tracker"], self.scene.robots)
        if self.out is not None and os.path.exists(os.path.join(self.out, "tracker.csv")):
            return _read_csv(os.path.join(self.out, "tracker.csv"))
        raise ValueError(f"this {self.backend} run has no tracker log (a run on a physics "
                         f"backend keeps one, unless logs=False)")

    def frames(self, camera="top", size=(640, 360), times=None, gl="auto"):
        """Frames of the run as the renderer draws them (``formation render``): a list of
        height × width × 3 uint8 arrays, one per time in ``times`` [s] (default: 10 evenly
        spaced), each at the first logged sample at or after it. ``camera``: "top", "chase" or
        "fixed"; ``gl``: the OpenGL context, "auto", "osmesa" or "egl" (the same pixels)."""
        columns = self._columns
        if columns is None:
            frame = self.trajectory  # read from the run directory
            columns = {k: frame[k].to_numpy(dtype=float) for k in ("t", "x", "y", "theta",
                                                                  "x_ref", "y_ref")}
        t = columns["t"]
        if times is None:
            times = [t[-1] * i / 9 for i in range(10)] if len(t) else []
        width, height = size
        return _core.render_frames(self.scene._core, self.backend, t,
                                   [columns[k] for k in ("x", "y", "theta", "x_ref", "y_ref")],
                                   camera, int(width), int(height), [float(x) for x in times],
                                   gl)

    @property
    def settled(self):
        """How many robots settled within 5 cm of their slot, naming the first few that did
        not (summary.json's ``settled``, the result line's words): a run that completed is not
        a formation that held."""
        return self.summary.get("settled", "")

    def __repr__(self):
        return f"<formation.Run {self.scene.name!r} [{self.backend}]: {self.status}, {self.settled}>"


def _read_csv(path):
    if _pandas is not None:
        # The files print the shortest text that reads back to each double: read it back exactly.
        return _pandas.read_csv(path, float_precision="round_trip")
    import numpy
    return dict(zip(open(path).readline().strip().split(","),
                    numpy.genfromtxt(path, delimiter=",", skip_header=1, dtype=None,
                                     encoding=None, unpack=True)))


def _run_arguments(backend, out, logs, overwrite, threads, laws, plugins):
    """Checks the arguments of one run (run, Simulation); the directory and the laws."""
    _check_type("backend", backend, (str,), "a backend name")
    _check_type("logs", logs, (bool,), "True or False")
    _check_type("overwrite", overwrite, (bool,), "True or False")
    _check_count("threads", threads, 1, _core.max_threads)
    out = _check_out(out)
    _law_entries(laws)
    return out, dict(laws or {})


def run(scene, backend="ideal", out=None, logs=True, overwrite=False, threads=1, laws=None,
        plugins=None):
    """Runs ``scene`` (a Scene, path, dict or YAML text) on ``backend`` (BACKENDS).
    ``out=None`` keeps everything in memory; ``out=DIR`` also writes the run directory as
    ``formation run --out DIR`` does. ``logs=False`` keeps no trajectory (and writes only the
    summary), for long runs whose log would not fit in memory. ``threads`` spreads a large
    formation's robots over threads (``--threads``; the same numbers for any count). ``laws``:
    Python laws by name ({"my_law": MyLaw()}) for the robots whose scene names them;
    ``plugins``: C++ plug-in laws to load (paths). Raises InputError for bad input; an unstable
    run comes back with ``status == "unstable"``, one whose Python law raised or returned a bad
    command with ``status == "error"`` and the traceback in ``message``."""
    out, given = _run_arguments(backend, out, logs, overwrite, threads, laws, plugins)
    scene = load_scene(scene, laws=laws, plugins=plugins)
    result = _core.run(scene._core, backend, out, logs, overwrite, int(threads), given)
    return Run(scene, backend, result, out or None)


class Comparison:
    """Backends on one scene, each compared with the first (``formation compare``):
    ``backends`` in order; ``runs`` (a dict of Runs by backend, with their trajectories, also
    reachable as attributes: ``ideal``, ``bullet``, ``ode``); for the second backend against
    the first, ``deviation`` (comparison.csv: second minus first), ``differences`` (the plain
    sentences) and ``summary`` (comparison.json); ``against(backend)`` the same for any later
    backend; ``engines`` (engines.json as a dict, or None with fewer than two physics engines)."""

    def __init__(self, scene, result, out):
        self.scene, self.out = scene, out
        self.status, self.message = result["status"], result["message"]
        self.backends = list(result["backends"])
        self.runs = {name: Run(scene, name, run, out and os.path.join(out, name))
                     for name, run in zip(self.backends, result["runs"])}
        self._against = {name: c for name, c in zip(self.backends[1:], result["comparisons"])}
        first = self._against[self.backends[1]]
        self.differences = list(first["differences"])
        self.summary = json.loads(first["json"])
        self._csv = first["csv"]
        self.engines = json.loads(result["engines_json"]) if result["engines_json"] else None

    def __getattr__(self, name):
        runs = self.__dict__.get("runs", {})
        if name in runs:
            return runs[name]
        raise AttributeError(f"{type(self).__name__!r} has no attribute {name!r}"
                             f" (backends: {', '.join(runs)})")

    def against(self, backend):
        """(differences, summary, deviation) of ``backend``'s run against the first's."""
        if backend not in self._against:
            raise ValueError(f"backend = {backend!r}: compared backends are "
                             f"{', '.join(self.backends[1:])}")
        c = self._against[backend]
        return list(c["differences"]), json.loads(c["json"]), _read_deviation(c["csv"])

    @property
    def deviation(self):
        """t, robot, dx, dy, dpos, dtheta per common sample (second backend minus first)."""
        return _read_deviation(self._csv)

    def __repr__(self):
        return (f"<formation.Comparison {self.scene.name!r} ({', '.join(self.backends)}): "
                f"{self.status}, {len(self.differences)} differences>")


def _read_deviation(csv):
    if _pandas is None:
        import numpy
        return numpy.genfromtxt(io.StringIO(csv), delimiter=",", names=True,
                                dtype=None, encoding=None)
    return _pandas.read_csv(io.StringIO(csv), float_precision="round_trip")


def compare(scene, out=None, logs=True, overwrite=False, laws=None, plugins=None,
            backends=("ideal", "bullet")):
    """Runs ``scene`` on each of ``backends`` (two or more, the first the reference; by default
    the ideal model and Bullet) and compares each with the first, as ``formation compare
    --backends`` does (``laws`` and ``plugins`` as run's; a Python law object serves the runs
    in turn, its reset() called before each)."""
    _check_type("logs", logs, (bool,), "True or False")
    _check_type("overwrite", overwrite, (bool,), "True or False")
    if isinstance(backends, str) or not all(isinstance(b, str) for b in backends):
        raise TypeError(f"backends = {backends!r}: expected a list of backend names")
    out = _check_out(out)
    scene = load_scene(scene, laws=laws, plugins=plugins)
    result = _core.compare(scene._core, list(backends), out, logs, overwrite, dict(laws or {}))
    return Comparison(scene, result, out or None)


def sweep(path, out=None, jobs=0, force=False, settings=None, laws=None, plugins=None,
          model_path=None):
    """Runs the sweep file ``path`` (``formation sweep``) into ``out`` (default: a new temporary
    directory), on ``jobs`` threads (0: one per core), and returns its results.csv as a
    DataFrame; the directory is ``results.attrs["out"]``. ``laws`` and ``plugins`` as run's;
    each run gets its own ``copy.deepcopy`` of a Python law (cases run at once)."""
    _check_type("path", path, (str, os.PathLike), "a sweep file path")
    _check_count("jobs", jobs, 0, _core.max_jobs)
    _check_type("force", force, (bool,), "True or False")
    if out is not None:
        _check_out(out)
    if not out:
        stem = os.path.splitext(os.path.basename(os.fspath(path)))[0]
        out = os.path.join(tempfile.mkdtemp(prefix="formation_sweep_"), stem)
    out = os.fspath(out)
    settings = [f"{k}={_yaml_value(v)}" for k, v in (settings or {}).items()]
    catalog = _laws(laws, plugins)
    outcome = _core.sweep(os.fspath(path), out, int(jobs), force, settings, dict(laws or {}),
                          catalog, _model_path(model_path))
    results = _read_csv(os.path.join(outcome["out"], "results.csv"))
    if _pandas is not None:
        results.attrs["out"] = outcome["out"]
        results.attrs["failed"] = outcome["failed"]
    return results


class Simulation:
    """A run stepped from Python (reinforcement learning, teleoperation, a law that needs the
    loop): ``Simulation(scene, backend="ideal", out=None, laws=None, ...)``.

    ``step(n=1, commands=None)`` takes n control steps; ``commands={"f2": (v_cmd, theta_cmd)}``
    replaces those robots' commands at every one of the n steps (the robots following f2 see
    it, as they would see f2's law's). ``t`` is the time of the next step, ``state`` a
    DataFrame of trajectory.csv's columns now: the pose and speed at ``t``, the commands held
    since the last step (NaN before the first) and each robot's true slot at ``t``. Its
    ``v_cmd`` and ``theta_cmd`` are therefore those computed at ``t - dt``, where
    trajectory.csv's row for ``t`` has the commands computed at ``t`` (held over the next dt).
    Compare logs read with pandas using ``float_precision="round_trip"`` (as ``Run`` does):
    the default parser can be off in the last bit. The run is over when
    ``done`` (duration/dt + 1 steps: the last computes and logs t = duration). ``close()``
    writes the run directory (when ``out`` is given) and returns the Run; closed before
    ``done``, its status is "interrupted". Stepped to the end it is ``run()`` to the bit."""

    def __init__(self, scene, backend="ideal", out=None, logs=True, overwrite=False, threads=1,
                 laws=None, plugins=None):
        out, given = _run_arguments(backend, out, logs, overwrite, threads, laws, plugins)
        self.scene = load_scene(scene, laws=laws, plugins=plugins)
        self.backend, self.out = backend, out or None
        self._sim = _core.Simulation(self.scene._core, backend, out, logs, overwrite,
                                     int(threads), given)
        self._run = None

    @property
    def t(self):
        return self._sim.t

    @property
    def done(self):
        return self._sim.done

    def step(self, n=1, commands=None):
        """Takes ``n`` control steps (fewer when the run ends first); returns self."""
        _check_count("n", n, 0, 2**31 - 1)
        if commands is not None:
            _check_type("commands", commands, (dict,), "a dict of robot name to (v_cmd, theta_cmd)")
        self._sim.step(int(n), dict(commands or {}))
        return self

    @property
    def state(self):
        return _table(self._sim.state(), self.scene.robots)

    def close(self):
        """Ends the run (writing its directory) and returns it as a Run."""
        if self._run is None:
            self._run = Run(self.scene, self.backend, self._sim.close(), self.out)
        return self._run

    def run_to_end(self):
        """Steps until done and closes: the same Run as ``formation.run``."""
        while not self.done:
            self.step(100000)
        return self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __repr__(self):
        return (f"<formation.Simulation {self.scene.name!r} [{self.backend}] at t = {self.t:g} s"
                f"{', done' if self.done else ''}>")


# The backends every docstring names, from the registry the command line takes them from.
_BACKEND_NAMES = ", ".join(f'"{name}"' for name in _core.backend_names()[:-1]) + \
    f' or "{_core.backend_names()[-1]}"'
for _function in (run, Simulation):
    if _function.__doc__:
        _function.__doc__ = _function.__doc__.replace("BACKENDS", _BACKEND_NAMES)
