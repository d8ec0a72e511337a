"""Laws written in Python and the step-by-step Simulation: the seam carries what a law needs
(the kanayama baseline written again equals the built-in one), every error path of a Python
law ends the run with status error and a message naming the robot, t and the traceback, and a
Simulation stepped to the end is run() to the bit."""
import importlib.util
import json
import os
import subprocess

import numpy
import pytest

import formation

SOURCE = os.environ.get("FORMATION_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ["FORMATION_BINARY"]
BASELINE = os.path.join(SOURCE, "scenes", "baseline_square.yaml")
PAPER = os.path.join(SOURCE, "scenes", "paper_square_limited.yaml")


def example_class(file_name, class_name):
    """A law class from examples/python_law/FILE_NAME.py."""
    spec = importlib.util.spec_from_file_location(
        file_name, os.path.join(SOURCE, "examples", "python_law", file_name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return getattr(module, class_name)


def example_law():
    return example_class("kanayama_law", "KanayamaLaw")


def short(path, seconds=10, laws=None, plugins=None, **settings):
    return formation.load_scene(path, {"time.duration": seconds, **settings}, laws=laws,
                                plugins=plugins)


class Hold:
    """Holds each robot's speed and heading."""

    def compute(self, t, level):
        return level.v, level.theta


def mixed_scene(law_of_f1):
    """The baseline scene on 10 s with f1 (and f3 following it in a chain) on `law_of_f1`."""
    return {
        "name": "mixed", "time": {"duration": 10, "dt": 0.001, "log_every": 0.01},
        "controller": {"law": "kanayama", "v_max": 3, "omega_max": 20,
                       "sliding_mode": {"lambda": 5, "k": 4}},
        "disturbance": {"v": "0.3*sin(t)", "theta": "0.3*sin(t)"},
        "communication": {"delay": 0.02},
        "leader": {"name": "leader", "start": {"x": 4, "y": 1, "v": 0.5, "theta": 0.78},
                   "path": {"x": "-5*sin(t/5)", "y": "t/5"}},
        "followers": [
            {"name": "f1", "distance": 1.4, "angle": 0.78, "controller": {"law": law_of_f1},
             "start": {"x": 2, "y": 0, "v": 0.6, "theta": 0.1}},
            {"name": "f2", "distance": 1.4, "angle": -0.78, "controller": {"law": "sliding_mode"},
             "start": {"x": 4, "y": -3, "v": 0.1, "theta": -0.2}},
            {"name": "f3", "follows": "f1", "distance": 1, "angle": 0,
             "start": {"x": 1, "y": -1, "v": 0.3, "theta": -0.3}}]}


def test_the_baseline_written_in_python_equals_the_built_in_law():
    built_in = formation.run(short(BASELINE))
    law = example_law()()
    scene = short(BASELINE, laws={"py_kanayama": law}, **{"controller.law": "py_kanayama"})
    mine = formation.run(scene, laws={"py_kanayama": law})
    assert built_in.status == mine.status == "ok", mine.message
    gap = numpy.hypot(built_in.trajectory["x"] - mine.trajectory["x"],
                      built_in.trajectory["y"] - mine.trajectory["y"])
    assert len(gap) == len(built_in.trajectory) and gap.max() < 1e-9


def test_mixed_laws_chains_and_delayed_links_match_the_built_in_one():
    law = example_law()()
    built_in = formation.run(mixed_scene("kanayama"))
    mine = formation.run(mixed_scene("py_kanayama"), laws={"py_kanayama": law})
    assert mine.status == "ok", mine.message
    assert [r["law"] for r in mine.summary["robots"]] == [
        "kanayama", "py_kanayama", "sliding_mode", "kanayama"]
    gap = numpy.hypot(built_in.trajectory["x"] - mine.trajectory["x"],
                      built_in.trajectory["y"] - mine.trajectory["y"])
    assert gap.max() < 1e-9


def test_a_law_sees_the_seams_inputs_by_name():
    seen = {}

    class Spy:
        keys = {"gain": (2.5, 0.0, 10.0)}

        def reset(self, robots):
            seen["robots"] = robots

        def compute(self, t, level):
            if level.index == 1 and "level" not in seen:
                seen["level"] = {k: (v.copy() if hasattr(v, "copy") else v)
                                 for k, v in vars(level).items()}
                seen["t"] = t
            return level.v, level.theta

    scene = mixed_scene("spy")
    scene["controller"] = {"law": "spy", "gain": 3, "v_max": 3}
    del scene["followers"][0]["controller"], scene["followers"][1]["controller"]
    scene["followers"][2]["follows"] = "leader"
    run = formation.run(scene, laws={"spy": Spy()})
    assert run.status == "ok", run.message
    level = seen["level"]
    assert list(level["names"]) == ["f1", "f2", "f3"] and list(level["robots"]) == [1, 2, 3]
    assert seen["t"] == 0.0
    for name in ("x", "y", "v", "theta", "received_x", "received_y", "received_v",
                 "received_theta", "received_v_cmd", "received_theta_cmd", "received_v_dot",
                 "received_heading_rate", "target_x", "target_y", "target_vx", "target_vy",
                 "target_ax", "target_ay", "lambda_v", "lambda_theta", "v_min", "v_max",
                 "omega_max", "forward_only"):
        assert level[name].shape == (3,), name
    assert list(level["x"]) == [2.0, 4.0, 1.0]  # the start states
    assert list(level["received_x"]) == [4.0, 4.0, 4.0]  # all follow the leader
    assert list(level["params"]["gain"]) == [3.0, 3.0, 3.0]
    assert list(level["v_max"]) == [3.0, 3.0, 3.0]
    assert seen["robots"][1]["name"] == "f1" and seen["robots"][1]["start"] == (2.0, 0.0, 0.6, 0.1)


@pytest.mark.parametrize("body, expected", [
    ("raise RuntimeError('no luck')", "RuntimeError: no luck"),
    ("return level.v", "expected a pair (v_cmd, theta_cmd)"),
    ("return level.v[:1], level.theta", "v_cmd of shape (1,); expected (2,), one per robot"),
    ("return level.v, 'fast'", "theta_cmd that is not numbers"),
    ("return level.v + 0j, level.theta", "v_cmd of complex numbers; expected real numbers"),
    ("return level.v * numpy.nan, level.theta", "gave robot f1 a non-finite command"),
])
def test_a_failing_law_ends_the_run_with_status_error_and_the_logs_kept(tmp_path, body, expected):
    namespace = {"numpy": numpy}
    exec("class Bad:\n    def compute(self, t, level):\n"
         "        if t < 0.5 or level.index == 0:\n            return level.v, level.theta\n"
         f"        {body}\n", namespace)
    yaml = mixed_scene("bad")
    for follower in yaml["followers"]:
        follower["controller"] = {"law": "bad"}
    out = tmp_path / "run"
    run = formation.run(yaml, out=out, laws={"bad": namespace["Bad"]()})
    assert run.status == "error"
    assert expected in run.message, run.message
    assert "t = 0.5 s" in run.message and "law bad" in run.message
    if "Error" in expected:
        assert "Traceback" in run.message and "robots f1, f2 (level 1)" in run.message
    summary = json.load(open(out / "summary.json"))
    assert summary["status"] == "error" and summary["message"] == run.message
    assert not (out / "unfinished.json").exists()
    assert len(run.trajectory) == 4 * 50  # every sample before t = 0.5 s


def test_ctrl_c_inside_a_python_law_interrupts_the_run_not_fails_the_law(tmp_path):
    # The law sends the SIGINT itself, from inside compute at t = 0.5 s: the signal arrives
    # while Python code of the law runs, for certain, as a Ctrl-C usually does with a slow law.
    import signal

    class Interrupted:
        def compute(self, t, level):
            if t >= 0.5:
                os.kill(os.getpid(), signal.SIGINT)
                sum(range(1000))  # Python raises KeyboardInterrupt in here
            return level.v, level.theta

    yaml = mixed_scene("interrupted")
    out = tmp_path / "run"
    with pytest.raises(KeyboardInterrupt):
        formation.run(yaml, out=out, laws={"interrupted": Interrupted()})
    summary = json.load(open(out / "summary.json"))
    assert summary["status"] == "interrupted", summary["message"]
    assert "failed" not in summary["message"]
    assert not (out / "unfinished.json").exists()


def test_a_law_whose_keys_are_not_numbers_is_named_with_its_key():
    class Words:
        keys = {"gain": "abc"}

        def compute(self, t, level):
            return level.v, level.theta

    with pytest.raises(ValueError, match=r"laws\['words'\]\.keys\['gain'\] = 'abc': expected a "
                                         r"default number, or \(default, low, high\) numbers"):
        formation.run(mixed_scene("words"), laws={"words": Words()})


def test_a_law_that_raises_in_reset_is_an_error_before_any_step():
    class Broken:
        def reset(self, robots):
            raise ValueError("bad robots")

        def compute(self, t, level):
            return level.v, level.theta

    run = formation.run(mixed_scene("broken"), laws={"broken": Broken()})
    assert run.status == "error" and "ValueError: bad robots" in run.message
    assert "law broken failed to start" in run.message


def test_laws_are_checked_before_running():
    with pytest.raises(TypeError, match="has no compute"):
        formation.run(mixed_scene("x"), laws={"x": object()})
    with pytest.raises(TypeError, match="laws: expected a dict"):
        formation.run(mixed_scene("x"), laws=[Hold()])
    with pytest.raises(formation.InputError, match="unknown law; available: sliding_mode, kanayama"):
        formation.run(mixed_scene("never_declared"))
    declared = formation.load_scene(mixed_scene("declared_only"), laws={"declared_only": Hold()})
    with pytest.raises(formation.InputError, match="was declared but not given to this run"):
        formation.run(declared)
    with pytest.raises(formation.InputError, match="a built-in law has that name"):
        formation.run(mixed_scene("kanayama"), laws={"kanayama": Hold()})


def test_a_python_law_in_a_comparison_and_a_sweep(tmp_path):
    law = example_law()()
    scene = short(BASELINE, 3, laws={"py_kanayama": law}, **{"controller.law": "py_kanayama"})
    comparison = formation.compare(scene, laws={"py_kanayama": law})
    built_in = formation.compare(short(BASELINE, 3))
    assert comparison.status == "ok", comparison.message
    # The ideal model to 1e-9 m; Bullet's contacts make the last bits of the two laws' NumPy
    # and libm sines grow to ~1e-9 m in 3 s, still far below anything physical.
    for backend, tolerance in (("ideal", 1e-9), ("bullet", 1e-6)):
        mine = getattr(comparison, backend).trajectory
        theirs = getattr(built_in, backend).trajectory
        assert numpy.abs(mine["x"] - theirs["x"]).max() < tolerance, backend
    sweep_file = tmp_path / "laws.yaml"
    sweep_file.write_text(
        f"scene: {BASELINE}\nset: {{time.duration: 2}}\n"
        "grid:\n  controller.law: [kanayama, py_kanayama]\n  controller.k_x: [1, 3]\n")
    results = formation.sweep(sweep_file, out=tmp_path / "sweep", jobs=2,
                              laws={"py_kanayama": example_law()()})
    assert list(results["law"]) == ["kanayama"] * 2 + ["py_kanayama"] * 2
    assert (results["status"] == "ok").all()
    assert list(results["max_final_error"][:2]) == pytest.approx(
        list(results["max_final_error"][2:]), abs=1e-9)


def test_a_simulation_stepped_to_the_end_is_run_to_the_bit(tmp_path):
    scene = short(PAPER, 2)
    reference = formation.run(scene, out=tmp_path / "run")
    sim = formation.Simulation(scene, out=tmp_path / "sim")
    assert sim.t == 0.0 and not sim.done
    state = sim.state
    assert list(state["x"]) == [4.0, 2.0, 4.0, 5.0] and numpy.isnan(state["v_cmd"]).all()
    sim.step(10)
    assert sim.t == pytest.approx(0.01)
    while not sim.done:
        sim.step(333)
    run = sim.close()
    assert run.status == "ok"
    assert run.trajectory.equals(reference.trajectory)
    assert open(tmp_path / "sim" / "trajectory.csv").read() == \
        open(tmp_path / "run" / "trajectory.csv").read()
    for name in ("robots", "steps", "status", "warnings"):
        assert run.summary[name] == reference.summary[name], name


def test_commands_from_outside_replace_a_robots_law_for_that_step():
    scene = short(PAPER, 1)
    sim = formation.Simulation(scene)
    for _ in range(200):
        sim.step(commands={"f2": (0.0, -0.2)})
    state = sim.state
    f2 = state[state["robot"] == "f2"]
    assert float(f2["v_cmd"].iloc[0]) == 0.0 and float(f2["theta_cmd"].iloc[0]) == -0.2
    # Held at Vc = 0 from V = 0.1 with λv = 10 (and the disturbance's share), it stopped.
    assert abs(float(f2["v"].iloc[0])) < 0.05
    # f1's law was not replaced.
    f1 = state[state["robot"] == "f1"]
    assert float(f1["v_cmd"].iloc[0]) != 0.0
    with pytest.raises(formation.InputError, match="no robot \"f9\""):
        sim.step(commands={"f9": (0, 0)})
    with pytest.raises(formation.InputError, match="two finite numbers"):
        sim.step(commands={"f1": (float("nan"), 0)})
    run = sim.close()
    assert run.status == "interrupted" and "before the end" in run.message


def test_commands_that_are_no_pair_are_named_not_a_cast_error():
    sim = formation.Simulation(short(BASELINE, seconds=1))
    for given in (0.5, "fast", (1.0,), (1.0, float("nan"))):
        with pytest.raises(formation.InputError,
                           match=r'commands\["f2"\] = .*: expected \(v_cmd, theta_cmd\), two '
                                 r'finite numbers'):
            sim.step(1, commands={"f2": given})
    sim.close()


def test_a_simulation_closed_early_leaves_a_finished_directory(tmp_path):
    sim = formation.Simulation(short(PAPER, 2), out=tmp_path / "sim")
    sim.step(100)
    assert (tmp_path / "sim" / "unfinished.json").exists()
    run = sim.close()
    assert run.status == "interrupted"
    assert not (tmp_path / "sim" / "unfinished.json").exists()
    assert json.load(open(tmp_path / "sim" / "summary.json"))["status"] == "interrupted"


def test_a_simulation_with_a_python_law_is_its_run():
    law = example_law()()
    scene = short(BASELINE, 2, laws={"py_kanayama": law}, **{"controller.law": "py_kanayama"})
    reference = formation.run(scene, laws={"py_kanayama": law})
    sim = formation.Simulation(scene, laws={"py_kanayama": law})
    run = sim.run_to_end()
    assert run.status == "ok", run.message
    assert run.trajectory.equals(reference.trajectory)


def test_a_law_given_to_one_call_is_unknown_to_the_next():
    # Each call has its own laws: a Python law or plug-in given to one is not left behind.
    plugin = os.environ["FORMATION_TEST_PLUGIN"]
    scene = mixed_scene("mine")
    assert formation.load_scene(scene, laws={"mine": Hold()}).robots
    assert "mine" in formation.law_names(laws={"mine": Hold()})
    assert "mine" not in formation.law_names()
    with pytest.raises(formation.InputError, match="unknown law"):
        formation.load_scene(scene)
    assert formation.run(scene, laws={"mine": Hold()}).status == "ok"
    with pytest.raises(formation.InputError, match="unknown law"):
        formation.run(scene)
    text = short(BASELINE, 3, **{"controller.law": "kanayama_plugin"}, plugins=[plugin]).to_yaml()
    assert formation.run(text, plugins=[plugin]).status == "ok"
    assert "kanayama_plugin" not in formation.law_names()
    with pytest.raises(formation.InputError, match="unknown law"):
        formation.run(text)


def test_a_plugin_law_from_python():
    plugin = os.environ["FORMATION_TEST_PLUGIN"]  # built and set by CTest (tests/CMakeLists.txt)
    assert formation.load_plugin(plugin) == "kanayama_plugin"
    assert "kanayama_plugin" in formation.law_names(plugins=[plugin])
    built_in = formation.run(short(BASELINE, 3))
    scene = short(BASELINE, 3, **{"controller.law": "kanayama_plugin"}, plugins=[plugin])
    mine = formation.run(scene, plugins=[plugin])
    assert mine.status == "ok", mine.message
    assert mine.trajectory.equals(built_in.trajectory)
    with pytest.raises(formation.InputError, match="cannot load it"):
        formation.load_plugin(os.path.join(os.path.dirname(plugin), "missing.so"))


def example_lpsi():
    return example_class("lpsi_law", "LpsiLaw")


@pytest.mark.parametrize("scene,settings", [
    ("chain.yaml", {}),
    ("reshape.yaml", {"time.duration": 20}),
    ("delay.yaml", {"time.duration": 10, "communication.loss": 0}),
    ("paper_square_limited.yaml", {"time.duration": 20, "followers[0].controller.law": "kanayama"}),
])
def test_lpsi_written_in_python_from_its_equations_is_the_built_in_law(scene, settings):
    """A turn-rate law written from the equations and the formation inputs alone."""
    path = os.path.join(SOURCE, "scenes", scene)
    law = example_lpsi()()
    # Every follower on the law, then the scene's own settings (a follower on another law).
    lpsi = {"followers[*].controller.law": "lpsi", **settings}
    mine_settings = {"followers[*].controller.law": "py_lpsi", **settings}
    built_in = formation.run(formation.load_scene(path, lpsi))
    mine = formation.run(formation.load_scene(path, mine_settings, laws={"py_lpsi": law}),
                         laws={"py_lpsi": law})
    assert built_in.status == mine.status == "ok", mine.message
    assert "lpsi" in [r["law"] for r in built_in.summary["robots"]]
    gap = numpy.hypot(built_in.trajectory["x"] - mine.trajectory["x"],
                      built_in.trajectory["y"] - mine.trajectory["y"])
    assert len(gap) == len(built_in.trajectory) and gap.max() < 1e-9


class Recorder:
    """Holds speed and heading, and keeps what each level was told of its formation."""

    def __init__(self):
        self.seen = {}

    def compute(self, t, level):
        if abs(t - 1.0) < 1e-9:
            self.seen[level.index] = {name: numpy.array(getattr(level, name)) for name in (
                "follows", "robots", "slot_distance", "slot_angle", "slot_distance_rate",
                "slot_angle_rate", "received_x", "received_v", "received_heading_rate",
                "received_theta_cmd")}
        return level.v, level.theta


def test_a_law_is_told_its_formation_and_the_leader_gets_nan():
    scene = {
        "name": "told", "time": {"duration": 2, "dt": 0.001, "log_every": 0.01},
        "controller": {"law": "recorder"},
        "leader": {"name": "l", "start": {"x": 0, "y": 0, "v": 0.5, "theta": 0},
                   "path": {"x": "t/2", "y": "0"}},
        "followers": [
            {"name": "a", "distance": 1.5, "angle": 0.5, "start": {"x": -1, "y": 0, "v": 0, "theta": 0}},
            {"name": "b", "follows": "a", "distance": "1 + 0.2*sin(t)", "angle": "0.3*t",
             "start": {"x": -2, "y": 0, "v": 0, "theta": 0}}]}
    law = Recorder()
    run = formation.run(scene, laws={"recorder": law})
    assert run.status == "ok", run.message
    leader, first, second = law.seen[0], law.seen[1], law.seen[2]
    assert list(leader["follows"]) == [-1]
    for name in ("slot_distance", "slot_angle", "slot_distance_rate", "slot_angle_rate",
                 "received_x", "received_v", "received_heading_rate", "received_theta_cmd"):
        assert numpy.isnan(leader[name]).all(), name
    assert list(first["follows"]) == [0] and list(second["follows"]) == [1]
    assert first["slot_distance"][0] == 1.5 and first["slot_angle"][0] == 0.5
    assert first["slot_distance_rate"][0] == 0.0 and first["slot_angle_rate"][0] == 0.0
    # d(t) = 1 + 0.2 sin t, φ(t) = 0.3 t at t = 1: the values and their rates (central
    # differences, h = 5e-4 s: error ~ h²/6 |d'''|).
    assert abs(second["slot_distance"][0] - (1 + 0.2 * numpy.sin(1.0))) < 1e-15
    assert abs(second["slot_angle"][0] - 0.3) < 1e-15
    assert abs(second["slot_distance_rate"][0] - 0.2 * numpy.cos(1.0)) < 1e-7
    assert abs(second["slot_angle_rate"][0] - 0.3) < 1e-9
    assert numpy.isfinite(first["received_x"]).all() and numpy.isfinite(second["received_v"]).all()


class BadOutput(Hold):
    output = "omega"


def test_a_law_declares_heading_or_turn_rate():
    with pytest.raises(ValueError, match=r"output = 'omega': expected \"heading\""):
        formation.run(mixed_scene("bad"), laws={"bad": BadOutput()})


class Spin(Hold):
    """A turn-rate law: its omega_cmd becomes theta + omega/lambda_theta."""
    output = "turn_rate"

    def compute(self, t, level):
        return numpy.zeros_like(level.v), numpy.full_like(level.v, 0.5)


def test_a_turn_rate_law_turns_at_its_rate():
    scene = short(BASELINE, 2, laws={"spin": Spin()}, **{"controller.law": "spin",
                                                        "disturbance": {"v": "0", "theta": "0"}})
    run = formation.run(scene, laws={"spin": Spin()})
    assert run.status == "ok", run.message
    last = run.trajectory[run.trajectory["t"] == run.trajectory["t"].max()]
    first = run.trajectory[run.trajectory["t"] == 0]
    # θ̇ = λθ (θc − θ) is ω_c at each control instant, and θ then closes on the held θc:
    # each step turns (ω_c/λθ)(1 − e^(−λθ dt)), 0.995 of ω_c dt here.
    lam, dt = 10.0, 0.001
    expected = 2000 * 0.5 / lam * (1 - numpy.exp(-lam * dt))
    turned = last["theta"].to_numpy() - first["theta"].to_numpy()
    assert numpy.allclose(turned, expected, atol=1e-9), (turned, expected)


LPSI_FILE = os.path.join(SOURCE, "examples", "python_law", "lpsi_law.py")


def cli(*arguments):
    return subprocess.run([BINARY, *arguments], capture_output=True, text=True)


def test_python_law_on_the_command_line_is_the_python_call_byte_for_byte(tmp_path):
    chain = os.path.join(SOURCE, "scenes", "chain.yaml")
    settings = {"followers[*].controller.law": "py_lpsi", "time.duration": 10}
    done = cli("run", chain, "--set", "followers[*].controller.law=py_lpsi", "--set", "time.duration=10",
               "--python-law", f"py_lpsi={LPSI_FILE}:LpsiLaw", "-q", "--out", str(tmp_path / "cli"))
    assert done.returncode == 0, done.stderr
    law = example_lpsi()()
    mine = formation.run(formation.load_scene(chain, settings, laws={"py_lpsi": law}),
                         laws={"py_lpsi": law}, out=str(tmp_path / "python"))
    assert mine.status == "ok", mine.message
    for name in ("trajectory.csv", "scene.yaml"):
        assert (tmp_path / "cli" / name).read_bytes() == (tmp_path / "python" / name).read_bytes()
    summary = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert [r["law"] for r in summary["robots"]] == ["sliding_mode"] + ["py_lpsi"] * 4
    assert summary["laws"]["py_lpsi"] == "Python"


def test_python_law_options_that_are_wrong_say_what_is_wrong(tmp_path):
    chain = os.path.join(SOURCE, "scenes", "chain.yaml")
    for spec, message in [
            ("bad", "expected NAME=FILE.py:CLASS"),
            (f"x={tmp_path}/none.py:C", "none.py: no such file"),
            (f"x={LPSI_FILE}:Nope", "has no class Nope"),
    ]:
        done = cli("validate", chain, "--python-law", spec)
        assert done.returncode == 1 and message in done.stderr, done.stderr
    # Validated with the law given, and a scene naming it without the option is refused.
    given = cli("validate", chain, "--set", "followers[*].controller.law=x",
                "--python-law", f"x={LPSI_FILE}:LpsiLaw")
    assert given.returncode == 0, given.stderr
    missing = cli("validate", chain, "--set", "followers[*].controller.law=x")
    assert missing.returncode == 1 and "unknown law" in missing.stderr


def test_python_law_runs_in_compare_and_in_a_sweep(tmp_path):
    chain = os.path.join(SOURCE, "scenes", "chain.yaml")
    spec = f"py_lpsi={LPSI_FILE}:LpsiLaw"
    compared = cli("compare", chain, "--duration", "2", "--backends", "ideal,ode", "--set",
                   "followers[*].controller.law=py_lpsi", "--python-law", spec, "-q",
                   "--out", str(tmp_path / "compare"))
    assert compared.returncode == 0, compared.stderr
    for backend in ("ideal", "ode"):
        summary = json.loads((tmp_path / "compare" / backend / "summary.json").read_text())
        assert summary["status"] == "ok" and summary["robots"][1]["law"] == "py_lpsi"
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"name: py\nscene: {chain}\nbackends: [ideal]\nset:\n  time.duration: 2\n"
                     f"grid:\n  k: [0.5, 2]\ntemplate:\n  followers[*].controller.law: py_lpsi\n"
                     f"  followers[*].controller.k_l: \"{{k}}\"\noutputs: summary\n")
    swept = cli("sweep", str(sweep), "--python-law", spec, "-q", "--out", str(tmp_path / "swept"))
    assert swept.returncode == 0, swept.stderr
    results = (tmp_path / "swept" / "results.csv").read_text()
    assert results.count("\n") == 3 and "py_lpsi" in results, results
    assert "ok" in results
