"""The Python package against the command line's results: every task in plans/ plans to its
expected plan (which `graspless check` and `cargo test` reproduce with the CLI), every found plan
verifies, dicts equal files, and bad input raises GrasplessError with the CLI's message."""

import json
import math
import pathlib

import numpy as np
import pytest

import graspless

ROOT = pathlib.Path(__file__).resolve().parents[2]
TASKS = sorted((ROOT / "plans").glob("*.toml"))


def without_seconds(d):
    if isinstance(d, dict):
        return {k: without_seconds(v) for k, v in d.items() if k != "seconds"}
    if isinstance(d, list):
        return [without_seconds(v) for v in d]
    return d


@pytest.mark.parametrize("task", TASKS, ids=[t.stem for t in TASKS])
def test_every_task_plans_as_the_cli(task):
    got = graspless.plan(task)
    want = json.loads(task.with_suffix(".plan.json").read_text())
    assert without_seconds(got.to_dict()) == without_seconds(want)
    if got.found:
        assert graspless.verify(got, task) == []
        assert got.positions.shape == (len(got), 3)
        assert got.forces.shape[0] == len(got)
        # NaN exactly where a finger is position-controlled.
        for i, modes in enumerate(got.modes):
            for j, m in enumerate(modes):
                assert math.isnan(got.forces[i, j]) == (m == "position")
    else:
        assert got.cost is None and got.no_plan["reason"] in ("infeasible", "budget")


def test_execution_verdicts_are_the_records():
    p = graspless.plan(ROOT / "plans" / "rock20_yaw_slide.toml")
    records = [s["execution"] for s in p.to_dict()["steps"]]
    assert p.executes == [r["executes"] for r in records]
    # The first two steps do not execute in the model (the planner searched again: they still do
    # not); the rest does.
    assert p.executes == [False, False, True] and records[0]["problems"]
    assert p.to_dict()["summary"]["execution_rounds"] >= 1
    tampered = p.to_dict()
    tampered["steps"][0]["execution"]["executes"] = True
    problems = graspless.verify(tampered)
    assert [q.field for q in problems] == ["steps[0]"] and "execution record" in problems[0].message


def test_a_dict_task_equals_its_file():
    import tomllib  # Python 3.11+

    path = ROOT / "plans" / "tumble.toml"
    spec = tomllib.loads(path.read_text())
    from_dict = graspless.plan(spec, base=path.parent)
    from_file = graspless.plan(path)
    assert without_seconds(from_dict.to_dict()) == without_seconds(from_file.to_dict())


def test_modes_of_the_paper_case():
    r = graspless.modes(ROOT / "examples" / "scenes" / "case1_pinch.toml")
    assert r.stable and r.best_modes == ["position", "force"]
    assert abs(r.best_stability - 2.372) < 1e-3
    assert np.isnan(r.best_forces[0]) and abs(r.best_forces[1] - 6.480) < 1e-3


def test_a_dict_scene_and_numpy_values():
    """A scene dict (which has no model paths) determines like its file; NumPy arrays and numbers
    and paths in a dict are taken as the plain values they hold."""
    import tomllib  # Python 3.11+

    path = ROOT / "examples" / "scenes" / "case1_pinch.toml"
    spec = tomllib.loads(path.read_text())
    from_dict, from_file = graspless.modes(spec).to_dict(), graspless.modes(path).to_dict()
    assert from_dict.pop("scene") == "<dict>.json"
    from_file.pop("scene")
    assert from_dict == from_file
    task = tomllib.loads((ROOT / "plans" / "tumble.toml").read_text())
    task["goal"]["position"] = np.array(task["goal"]["position"])
    task["object"]["mass"] = np.float32(task["object"]["mass"])
    task["fingers"]["count"] = np.int64(task["fingers"]["count"])
    task["object"]["model"] = pathlib.Path(task["object"]["model"])
    got = graspless.plan(task, base=ROOT / "plans")
    want = graspless.plan(ROOT / "plans" / "tumble.toml")
    assert without_seconds(got.to_dict()) == without_seconds(want.to_dict())


def test_a_dict_error_names_its_field_without_a_json_position():
    import tomllib  # Python 3.11+

    task = tomllib.loads((ROOT / "plans" / "tumble.toml").read_text())
    for value in (float("nan"), float("inf")):
        bad = dict(task, object=dict(task["object"], mass=value))
        with pytest.raises(graspless.GrasplessError, match=r"^<dict>: object\.mass: must be a finite number"):
            graspless.plan(bad, base=ROOT / "plans")
    bad = dict(task, goal=dict(task["goal"], position=[0.1, 0.0, 0.0]))
    with pytest.raises(graspless.GrasplessError) as e:
        graspless.plan(bad, base=ROOT / "plans")
    assert str(e.value) == "<dict>.json: field `goal.position`: has more elements than it takes"


def test_run_a_script_and_show_it(tmp_path):
    p = graspless.run(ROOT / "examples" / "scripts" / "tumble_pinch.toml")
    assert p.status == "no_plan" and np.isnan(p.stability[0])
    good = graspless.plan(ROOT / "plans" / "slide.toml")
    out = tmp_path / "slide.html"
    graspless.show(good, out)
    assert out.read_text().startswith("<!DOCTYPE html>")
    graspless.show(good, tmp_path / "slide.svg")
    assert "<svg" in (tmp_path / "slide.svg").read_text()


def test_a_tampered_plan_is_reported_by_field():
    p = graspless.plan(ROOT / "plans" / "slide.toml").to_dict()
    p["steps"][1]["stability"] *= 2
    problems = graspless.verify(p)
    assert problems and any(q.field == "steps[1]" for q in problems)


def test_bad_input_raises_the_cli_message(tmp_path):
    with pytest.raises(graspless.GrasplessError, match="No such file"):
        graspless.plan(tmp_path / "missing.toml")
    spec = {"name": "x", "object": {"model": "nowhere.obj", "mass": 1.0}}
    with pytest.raises(graspless.GrasplessError, match="environment|fingers|start|goal|missing field"):
        graspless.plan(spec)
    bad = tmp_path / "bad.toml"
    bad.write_text((ROOT / "plans" / "slide.toml").read_text().replace("mass = 1.0", "mass = -1.0"))
    with pytest.raises(graspless.GrasplessError, match="mass"):
        graspless.plan(bad)
    with pytest.raises(TypeError):
        graspless.plan(42)
    with pytest.raises(graspless.GrasplessError, match="extension"):
        graspless.show(ROOT / "plans" / "slide.plan.json", tmp_path / "x.png")


STICK = """
name = "stick"
[object]
model = "stick.obj"
mass = 0.3
[environment]
gravity = 9.8
friction = 0.4
[fingers]
count = 2
friction = 0.6
max_normal_force = 10.0
grid = 3
[planner]
primitives = ["slide", "tumble"]
time_limit_s = 120.0
max_expansions = 100000
[start]
down = [0.0, 0.0, -1.0]
position = [0.0, 0.0]
[goal]
down = [0.0, 0.0, 1.0]
position = [0.0, 0.0]
yaw_deg = 90.0
position_tolerance = 0.1
"""


def _stick(tmp_path):
    a, b, c = 0.3, 0.03, 0.02
    v = [(x, y, z) for x in (-a, a) for y in (-b, b) for z in (-c, c)]
    f = [(1, 3, 4, 2), (5, 6, 8, 7), (1, 2, 6, 5), (3, 7, 8, 4), (1, 5, 7, 3), (2, 4, 8, 6)]
    (tmp_path / "stick.obj").write_text(
        "".join("v %g %g %g\n" % p for p in v) + "".join("f %d %d %d %d\n" % q for q in f)
    )
    (tmp_path / "stick.toml").write_text(STICK)
    return tmp_path / "stick.toml"


def test_ctrl_c_stops_a_long_plan(tmp_path):
    """SIGINT during a plan of several seconds raises KeyboardInterrupt within a second."""
    import signal
    import subprocess
    import sys
    import time

    stick = _stick(tmp_path)
    code = (
        "import sys, graspless\n"
        "print('started', flush=True)\n"
        "try:\n"
        f"    graspless.plan({str(stick)!r})\n"
        "except KeyboardInterrupt:\n"
        "    print('interrupted', flush=True); sys.exit(3)\n"
        "print('finished', flush=True)\n"
    )
    p = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert p.stdout.readline().strip() == "started"
    time.sleep(1.5)
    sent = time.perf_counter()
    p.send_signal(signal.SIGINT)
    out, _ = p.communicate(timeout=30)
    took = time.perf_counter() - sent
    assert p.returncode == 3 and "interrupted" in out, out
    assert took < 1.0, f"stopped {took:.2f} s after Ctrl-C"


def test_ctrl_c_stops_the_calls_of_other_threads_too(tmp_path):
    """A Ctrl-C stops every graspless call in the process: one running in a worker thread raises
    KeyboardInterrupt as well, instead of returning a plan that reads as stopped by its time limit."""
    import subprocess
    import sys

    stick = _stick(tmp_path)
    code = (
        "import concurrent.futures, os, signal, sys, threading, graspless\n"
        "ex = concurrent.futures.ThreadPoolExecutor(1)\n"
        f"worker = ex.submit(graspless.plan, {str(stick)!r})\n"
        "threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()\n"
        "try:\n"
        f"    graspless.plan({str(stick)!r})\n"
        "except KeyboardInterrupt:\n"
        "    print('main interrupted', flush=True)\n"
        "try:\n"
        "    p = worker.result()\n"
        "    print('worker returned', p.status, p.no_plan, flush=True)\n"
        "except KeyboardInterrupt as e:\n"
        "    print('worker interrupted', e, flush=True)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60).stdout
    assert "main interrupted" in out and "worker interrupted" in out, out
