"""The Python package against the command line: the same scenes give the same numbers, the
same bad input the same messages. Run by CTest (tests/CMakeLists.txt) with PYTHONPATH pointing
at build/python and FORMATION_BINARY at the formation command."""
import concurrent.futures
import json
import os
import resource
import signal
import subprocess
import sys
import textwrap
import time

import numpy
import pandas
import pytest

import formation

SOURCE = os.environ.get("FORMATION_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
BINARY = os.environ["FORMATION_BINARY"]
PAPER = os.path.join(SOURCE, "scenes", "paper_square_limited.yaml")


def cli(*args):
    return subprocess.run([BINARY, *args], capture_output=True, text=True)


def cli_run(tmp_path, scene, *options):
    out = tmp_path / "cli"
    result = cli("run", scene, "-q", "--out", str(out), *options)
    assert result.returncode == 0, result.stderr
    return out


def test_a_scene_loads_from_a_file_a_dict_or_yaml_text():
    scene = formation.load_scene(PAPER)
    assert scene.name == "paper-square-limited"
    assert scene.robots == ["leader", "f1", "f2", "f3"]
    text = open(PAPER).read()
    assert formation.load_scene(text).to_yaml().split("\n", 1)[1] == scene.to_yaml().split("\n", 1)[1]
    as_dict = {"name": "two", "time": {"duration": 2, "dt": 0.001, "log_every": 0.01},
               "leader": {"name": "a", "start": {"x": 0, "y": 0, "v": 1}, "path": {"x": "t", "y": "0"}},
               "followers": [{"name": "b", "distance": 1, "angle": 0, "start": {"x": -1, "y": 0}}]}
    assert formation.load_scene(as_dict).robots == ["a", "b"]


def test_with_set_uses_the_key_paths_of_set(tmp_path):
    scene = formation.load_scene(PAPER).with_set({"controller.k": 6, "followers[*].start.v": 0.0})
    assert scene.settings == ["controller.k=6", "followers[*].start.v=0.0"]
    run = formation.run(scene)
    out = cli_run(tmp_path, PAPER, "--set", "controller.k=6", "--set", "followers[*].start.v=0.0")
    assert_trajectory_equals_csv(run.trajectory, out / "trajectory.csv")


def assert_trajectory_equals_csv(frame, path):
    csv = pandas.read_csv(path, float_precision="round_trip")
    assert list(frame.columns) == list(csv.columns)
    assert len(frame) == len(csv)
    assert (frame["robot"].astype(str).to_numpy() == csv["robot"].to_numpy()).all()
    for column in csv.columns:
        if column == "robot":
            continue
        # trajectory.csv prints the shortest text that reads back to the same double: equal bits.
        numpy.testing.assert_array_equal(frame[column].to_numpy(), csv[column].to_numpy(), err_msg=column)


@pytest.mark.parametrize("backend,options", [("ideal", []), ("bullet", ["--duration", "3"])])
def test_a_run_in_memory_gives_the_numbers_of_the_command_line(tmp_path, backend, options):
    scene = formation.load_scene(PAPER)
    if options:
        scene = scene.with_set({"time.duration": 3})
    run = formation.run(scene, backend=backend, out=None)
    assert run.status == "ok" and run.out is None
    out = cli_run(tmp_path, PAPER, "--backend", backend, *options)
    assert_trajectory_equals_csv(run.trajectory, out / "trajectory.csv")
    if backend == "bullet":
        assert_trajectory_equals_csv(run.tracker, out / "tracker.csv")
    cli_summary = json.load(open(out / "summary.json"))
    # The CLI's summary names the file it was given and the run's overrides; the rest is equal.
    for key in ("robots", "plant", "status", "steps", "warnings", "links"):
        assert run.summary.get(key) == cli_summary.get(key), key


def test_a_run_with_a_directory_writes_what_the_command_line_writes(tmp_path):
    run = formation.run(PAPER, backend="bullet", out=tmp_path / "py", overwrite=True)
    # .formation: the lock every writer of a run directory holds while it writes.
    assert sorted(os.listdir(tmp_path / "py")) == [".formation", "scene.yaml", "summary.json",
                                                   "timing.json", "tracker.csv", "trajectory.csv"]
    assert list(run.tracker.columns)[:3] == ["t", "robot", "v_cmd"]
    with pytest.raises(formation.InputError, match="already holds a run"):
        formation.run(PAPER, out=tmp_path / "py")


@pytest.mark.parametrize("broken", ["wrong_type_number.yaml", "cyclic_follows.yaml",
                                    "shape_distance_not_positive.yaml", "obstacle_on_start.yaml"])
def test_bad_input_raises_input_error_with_the_command_lines_message(broken):
    path = os.path.join(SOURCE, "tests", "bad_input", broken)
    result = cli("run", path, "--out", "/nonexistent/never")
    assert result.returncode == 1
    with pytest.raises(formation.InputError) as error:
        formation.run(path)
    assert isinstance(error.value, ValueError)
    assert result.stderr.strip() == "formation: error: " + str(error.value)


def test_a_bad_set_names_the_set_and_the_key():
    result = cli("validate", PAPER, "--set", "controller.kk=6")
    with pytest.raises(formation.InputError) as error:
        formation.load_scene(PAPER).with_set({"controller.kk": 6})
    assert result.stderr.strip() == "formation: error: " + str(error.value)
    assert "did you mean 'k'" in str(error.value)


def test_an_unstable_run_is_a_status_not_an_exception():
    # The unlimited paper scene at a control period of 0.5 s blows up (as in fault_test).
    scene = formation.load_scene(os.path.join(SOURCE, "scenes", "paper_square.yaml")).with_set(
        {"time.dt": 0.5, "time.log_every": 0.5})
    run = formation.run(scene)
    assert run.status == "unstable", run.message
    assert "diverged" in run.message or "non-finite" in run.message
    assert len(run.trajectory) > 0


def test_compare_gives_both_runs_their_deviation_and_the_differences(tmp_path):
    scene = formation.load_scene(PAPER).with_set({"time.duration": 5})
    result = formation.compare(scene)
    out = tmp_path / "cli"
    assert cli("compare", PAPER, "-q", "--duration", "5", "--out", str(out)).returncode == 0
    cli_comparison = json.load(open(out / "comparison.json"))
    assert result.differences == cli_comparison["differences"]
    assert result.summary["robots"] == cli_comparison["robots"]
    deviation = result.deviation
    csv = pandas.read_csv(out / "comparison.csv", float_precision="round_trip")
    for column in ("dx", "dy", "dpos", "dtheta"):
        numpy.testing.assert_array_equal(deviation[column].to_numpy(), csv[column].to_numpy())
    assert result.ideal.summary["robots"] == json.load(open(out / "ideal" / "summary.json"))["robots"]
    for backend in ("ideal", "bullet"):
        run = getattr(result, backend)
        assert_trajectory_equals_csv(run.trajectory, out / backend / "trajectory.csv")
    assert_trajectory_equals_csv(result.bullet.tracker, out / "bullet" / "tracker.csv")


def test_compare_on_four_backends_matches_the_cli_and_names_the_engines(tmp_path):
    scene = formation.load_scene(PAPER).with_set({"time.duration": 2})
    result = formation.compare(scene, backends=["ideal", "bullet", "ode", "mujoco"])
    assert result.backends == ["ideal", "bullet", "ode", "mujoco"]
    out = tmp_path / "cli"
    assert cli("compare", PAPER, "-q", "--duration", "2", "--backends", "ideal,bullet,ode,mujoco",
               "--out", str(out)).returncode == 0
    differences, summary, deviation = result.against("ode")
    cli_ode = json.load(open(out / "comparison_ode.json"))
    assert (summary["first"], summary["second"]) == ("ideal", "ode")
    assert differences == cli_ode["differences"]
    csv = pandas.read_csv(out / "comparison_ode.csv", float_precision="round_trip")
    numpy.testing.assert_array_equal(deviation["dpos"].to_numpy(), csv["dpos"].to_numpy())
    assert result.engines == json.load(open(out / "engines.json"))
    assert result.engines["engines"] == ["bullet", "ode", "mujoco"]
    assert_trajectory_equals_csv(result.ode.trajectory, out / "ode" / "trajectory.csv")
    assert_trajectory_equals_csv(result.mujoco.trajectory, out / "mujoco" / "trajectory.csv")
    assert_trajectory_equals_csv(result.mujoco.tracker, out / "mujoco" / "tracker.csv")
    assert result.mujoco.summary["plant"]["mujoco_solver"] == "newton"
    with pytest.raises(ValueError, match="compared backends are bullet, ode, mujoco"):
        result.against("ideal")
    with pytest.raises(formation.InputError, match="listed twice"):
        formation.compare(scene, backends=["ideal", "ideal"])


SMALL_SWEEP = textwrap.dedent("""\
    name: small
    scene: {scene}
    set: {{time.duration: 2}}
    grid: {{controller.k: [2, 4]}}
    backends: [ideal]
    outputs: summary
    """)


def test_a_sweep_gives_the_results_of_the_command_line(tmp_path):
    sweep_file = tmp_path / "small.yaml"
    sweep_file.write_text(SMALL_SWEEP.format(scene=PAPER))
    results = formation.sweep(sweep_file, out=tmp_path / "py", jobs=2)
    assert cli("sweep", str(sweep_file), "-q", "--out", str(tmp_path / "cli")).returncode == 0
    csv = pandas.read_csv(tmp_path / "cli" / "results.csv", float_precision="round_trip")
    assert list(results.columns) == list(csv.columns)
    pandas.testing.assert_frame_equal(results.drop(columns=["wall_time"], errors="ignore"),
                                      csv.drop(columns=["wall_time"], errors="ignore"))
    assert results.attrs["failed"] == 0


def test_runs_in_threads_run_at_once_and_give_the_same_results():
    scenes = [formation.load_scene(PAPER).with_set({"controller.k": k, "time.duration": 20})
              for k in (2, 3, 4, 5)]
    alone = [formation.run(s).trajectory for s in scenes]
    start = time.perf_counter()
    with concurrent.futures.ThreadPoolExecutor(max_workers=4) as pool:
        together = list(pool.map(lambda s: formation.run(s).trajectory, scenes))
    for a, b in zip(alone, together):
        pandas.testing.assert_frame_equal(a, b)


def test_ctrl_c_interrupts_a_long_run_promptly_and_the_process_goes_on(tmp_path):
    # The signal is sent once the run's directory says it has begun, so it lands inside the
    # run for certain; the run lasts 100000 s of simulated time, hours on any machine, so
    # ending at all is ending promptly.
    out = tmp_path / "run"
    script = textwrap.dedent(f"""\
        import sys, time, formation
        scene = formation.load_scene({PAPER!r}).with_set({{"time.duration": 100000}})
        start = time.perf_counter()
        try:
            formation.run(scene, out={str(out)!r}, logs=False)
            print("not interrupted")
        except KeyboardInterrupt:
            print(f"interrupted after {{time.perf_counter() - start:.2f}} s", flush=True)
        run = formation.run({PAPER!r})
        print("then", run.status)
        """)
    process = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True,
                               env=os.environ)
    deadline = time.monotonic() + 120
    while not (out / "unfinished.json").exists() and process.poll() is None:
        assert time.monotonic() < deadline, "the run did not begin"
        time.sleep(0.002)
    process.send_signal(signal.SIGINT)
    output, _ = process.communicate(timeout=120)
    assert "interrupted after" in output, output
    assert "then ok" in output
    assert json.load(open(out / "summary.json"))["status"] == "interrupted"


def test_memory_stays_flat_over_a_thousand_runs():
    scene = formation.load_scene(PAPER).with_set({"time.duration": 0.2})
    for _ in range(50):
        formation.run(scene).trajectory
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    for _ in range(1000):
        run = formation.run(scene)
        assert run.status == "ok"
        run.trajectory
    grown_kb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - before
    assert grown_kb < 10_000, f"{grown_kb} kB more after 1000 runs"


def test_help_describes_run():
    assert "in memory" in formation.run.__doc__
    # the registry's backends, each named
    assert '("ideal", "bullet", "ode" or "mujoco")' in formation.run.__doc__
    assert "InputError" in formation.load_scene.__doc__


def test_frames_are_the_frames_formation_render_draws(tmp_path):
    import matplotlib.image
    scene_file = os.path.join(SOURCE, "scenes", "obstacles.yaml")
    run = formation.run(formation.load_scene(scene_file).with_set({"time.duration": 2}))
    frames = run.frames(camera="chase", size=(320, 180), times=[1.0, 0.0])
    assert [f.shape for f in frames] == [(180, 320, 3)] * 2 and frames[0].dtype == numpy.uint8
    out = cli_run(tmp_path, scene_file, "--duration", "2")
    result = cli("render", str(out), "-q", "--camera", "chase", "--size", "320x180", "--fps", "30",
                 "--out", str(tmp_path / "frames"))
    assert result.returncode == 0, result.stderr
    for frame, name in ((frames[0], "frame_00030.png"), (frames[1], "frame_00000.png")):
        png = (matplotlib.image.imread(tmp_path / "frames" / name)[:, :, :3] * 255).round()
        assert numpy.abs(png - frame.astype(float)).mean() < 0.5, name
    # Not a blank image: the scene's colours are there.
    assert len(numpy.unique(frames[0].reshape(-1, 3), axis=0)) > 100
    # Either GL context draws the same pixels.
    for gl in ("osmesa", "egl"):
        again = run.frames(camera="chase", size=(320, 180), times=[1.0, 0.0], gl=gl)
        assert all(numpy.array_equal(a, b) for a, b in zip(again, frames)), gl
    with pytest.raises(formation.InputError, match="outside the run"):
        run.frames(times=[3.0])
    with pytest.raises(formation.InputError, match="gl vulkan: unknown GL backend"):
        run.frames(gl="vulkan")


def test_frames_draw_each_robot_of_a_mixed_formation_as_itself():
    # The mixed scene's Pioneer leads TurtleBots; the same run drawn with every robot on the
    # Pioneer (the first robot's model) has larger robots where the TurtleBots are.
    scene_file = os.path.join(SOURCE, "scenes", "mixed_pioneer_turtlebots.yaml")
    mixed = formation.load_scene(scene_file).with_set({"time.duration": 1})
    pioneer = os.path.join(SOURCE, "models", "pioneer3dx", "pioneer3dx.urdf")
    same = mixed.with_set({f"followers[{i}].model": pioneer for i in range(3)})
    drawn = [formation.run(s).frames(camera="top", size=(480, 270), times=[1.0])[0]
             for s in (mixed, same)]
    # The followers' colours (render/frame_scene.cc's palette), hue matched as shading scales it.
    palette = numpy.array([[0.15, 0.45, 0.85], [0.20, 0.68, 0.30], [0.95, 0.60, 0.10]])

    def follower_pixels(frame):
        rgb = frame.astype(float) / 255.0
        total = rgb.sum(axis=2, keepdims=True) + 1e-9
        count = 0
        for colour in palette:
            shaded = numpy.clip(rgb * colour.sum() / total, 0, 1)
            count += int((numpy.abs(shaded - colour).sum(axis=2) < 0.2).sum())
        return count

    counts = [follower_pixels(f) for f in drawn]
    assert 20 < counts[0] < 0.5 * counts[1], counts


def test_identify_recovers_the_lags_of_the_ideal_robot_and_refuses_half_a_pair():
    diffbot = os.path.join(SOURCE, "models", "diffbot.yaml")
    fit = formation.identify(diffbot, backend="ideal", lambda_v=6.0, lambda_theta=3.0)
    assert abs(fit["lambda_v"] - 6.0) < 0.3 and abs(fit["lambda_theta"] - 3.0) < 0.15
    assert fit["v_max"] == float("inf")
    assert "robot: {lambda_v: 6, lambda_theta: 3}" in fit["scene_block"]
    assert len(fit["steps"]) == 10 and fit["steps"][0]["body"].shape == fit["steps"][0]["t"].shape
    with pytest.raises(formation.InputError, match="go together"):
        formation.identify(diffbot, lambda_v=6.0)
    with pytest.raises(formation.InputError, match="unknown backend"):
        formation.identify(diffbot, backend="chrono", lambda_v=1.0, lambda_theta=1.0)


def test_without_pandas_tables_are_dicts_of_numpy_arrays():
    script = textwrap.dedent(f"""\
        import sys
        sys.modules["pandas"] = None  # as if pandas were not installed
        import numpy, formation
        run = formation.run({PAPER!r})
        table = run.trajectory
        assert isinstance(table, dict), type(table)
        assert all(isinstance(v, numpy.ndarray) for v in table.values())
        assert len(table["x"]) == 24004 and table["robot"].dtype == numpy.int32
        print("ok")
        """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            env=os.environ)
    assert result.stdout.strip() == "ok", result.stderr


def test_threads_give_the_same_numbers():
    # 1 + 1100 followers: enough robots for the law and the plant to be split in parts.
    followers = "".join(
        f"  - {{name: f{i}, distance: {1 + 0.01 * (i % 90)}, angle: {-1.2 + 0.1 * (i % 25)},"
        f" start: {{x: {-0.2 * (i % 40)}, y: {0.2 * (i // 40)}, v: 0.3, theta: 0.5}}}}\n"
        for i in range(1100))
    scene = formation.load_scene(
        "name: wide\ntime: {duration: 0.2, dt: 0.001, log_every: 0.01}\n"
        "leader: {name: leader, start: {x: 0, y: 0, v: 0.5, theta: 0}, path: {x: t, y: '0'}}\n"
        "followers:\n" + followers)
    one = formation.run(scene, threads=1)
    two = formation.run(scene, threads=2)
    assert one.trajectory.equals(two.trajectory)
    assert one.summary == two.summary
    with pytest.raises(ValueError, match="threads = 0"):
        formation.run(scene, threads=0)


def test_a_million_followers_are_refused_before_the_scene_is_written_out():
    followers = {f"f{i}": {"distance": 1} for i in range(10**6)}
    scene = {"name": "huge", "leader": {"name": "l", "start": {"x": 0, "y": 0, "v": 0, "theta": 0},
                                        "path": {"x": "t", "y": "0"}}, "followers": followers}
    with pytest.raises(formation.InputError, match="lists 1000000 robots; at most 100000"):
        formation.load_scene(scene)
    with pytest.raises(formation.InputError, match="lists 1000000 robots"):
        formation.run(scene)


def test_wrong_argument_types_are_type_errors_and_bad_counts_value_errors():
    with pytest.raises(TypeError, match="scene: expected a Scene"):
        formation.run(None)
    with pytest.raises(TypeError, match="threads: expected an integer"):
        formation.run(PAPER, threads="4")
    with pytest.raises(ValueError, match=r"threads = 1000000: must be in \[1, 256\]"):
        formation.run(PAPER, threads=10**6)
    with pytest.raises(ValueError, match="out = ''"):
        formation.run(PAPER, out="")
    with pytest.raises(ValueError, match="jobs = 100000"):
        formation.sweep(os.path.join(SOURCE, "sweeps", "disturbance_robustness.yaml"), jobs=100000)


def test_a_run_says_how_many_robots_settled_not_only_that_it_completed():
    chain = formation.run(os.path.join(SOURCE, "tests", "app", "scenes", "chain8.yaml"))
    assert chain.status == "ok"
    # r7 and r8 end metres off; r6 gets under 5 cm only near the end, so its side is the
    # summary's (as tests/app/cli_test.cc checks it).
    unsettled = [r["name"] for r in chain.summary["robots"] if r["settling_time"] is None]
    assert unsettled[-2:] == ["r7", "r8"] and len(unsettled) <= 3
    words = f"{9 - len(unsettled)} of 9 robots settled within 5 cm (not {', '.join(unsettled)})"
    assert chain.settled == words
    assert repr(chain) == f"<formation.Run 'chain8' [ideal]: ok, {words}>"
    assert formation.run(PAPER).settled == "all 4 robots settled within 5 cm"


def test_the_tracker_log_of_any_physics_backend(tmp_path):
    # Run.tracker took only bullet runs ("only bullet runs have a tracker log").
    scene = formation.load_scene(PAPER).with_set({"time.duration": 1})
    for engine in ("ode", "mujoco"):
        written = formation.run(scene, backend=engine, out=tmp_path / engine)
        assert_trajectory_equals_csv(written.tracker, tmp_path / engine / "tracker.csv")
        in_memory = formation.run(scene, backend=engine)
        pandas.testing.assert_frame_equal(in_memory.tracker, written.tracker)
    with pytest.raises(ValueError, match="this ideal run has no tracker log"):
        formation.run(scene).tracker


def test_package_meshes_come_from_the_calls_model_path(tmp_path, monkeypatch):
    # A TurtleBot3 burger whose meshes are package://tb3_description/..., found only through
    # the call's model_path (or FORMATION_MODEL_PATH), never from an earlier call's.
    shipped = os.path.join(SOURCE, "models", "turtlebot3_burger")
    meshes = tmp_path / "share" / "tb3_description" / "meshes"
    meshes.mkdir(parents=True)
    for mesh in ("turtlebot3_burger_base.obj", "turtlebot3_burger_wheel.obj"):
        (meshes / mesh).write_bytes(open(os.path.join(shipped, "meshes", mesh), "rb").read())
    robot = tmp_path / "robot"
    robot.mkdir()
    urdf = open(os.path.join(shipped, "turtlebot3_burger.urdf")).read()
    (robot / "burger.urdf").write_text(urdf.replace('"meshes/', '"package://tb3_description/meshes/'))
    (robot / "scene.yaml").write_text(textwrap.dedent("""\
        name: package-burger
        time: {duration: 0.2, dt: 0.001}
        model: burger.urdf
        controller: {v_max: 0.2, omega_max: 2.0}
        robot: {lambda_v: 5, lambda_theta: 2}
        leader: {name: a, start: {x: 0, y: 0, v: 0.1}, path: {x: "0.1*t", y: "0"}}
        followers:
          - {name: b, distance: 0.5, angle: 0, start: {x: -0.5, y: 0, v: 0.1}}
        """))
    monkeypatch.delenv("FORMATION_MODEL_PATH", raising=False)
    share = str(tmp_path / "share")
    found = formation.load_scene(str(robot / "scene.yaml"), model_path=[share])
    assert found.model_path == [share]
    assert formation.run(found, backend="bullet").summary["status"] == "ok"
    # The path stays with its scene: a scene changed with with_set keeps it.
    assert found.with_set({"time.duration": 0.1}).model_path == [share]
    bare = formation.load_scene(str(robot / "scene.yaml"))
    assert bare.model_path == []
    with pytest.raises(formation.InputError, match="package 'tb3_description'"):
        formation.run(bare, backend="bullet")
    monkeypatch.setenv("FORMATION_MODEL_PATH", share)
    assert formation.load_scene(str(robot / "scene.yaml")).model_path == [share]
