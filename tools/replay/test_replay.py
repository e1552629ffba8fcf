"""Replays every feasible plan in plans/ in MuJoCo, with the three controls that must fail.

    /tmp/mjvenv/bin/python -m pytest tools/replay/test_replay.py -s

Skipped when `mujoco` is not importable.  Slow (about 20 min of CPU for all the plans with their
controls); REPLAY_JOBS (default 2) replays plans in parallel, REPLAY_PLANS (a glob, default
`*.plan.json`) selects plans, REPLAY_RESULTS names a JSON file the results are written to.

Whether a nominal plan follows is recorded (printed, and written to REPLAY_RESULTS), not asserted:
many plans are expected not to execute yet.  What is asserted: every replay runs to the end without
the simulation diverging, and each control fails on most plans (forces x 0.2, the most loaded finger
removed, every finger force-controlled at 1 N).
"""

import glob
import json
import os
import sys

import pytest

pytest.importorskip("mujoco")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import replay  # noqa: E402

PLANS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "plans")
PATTERN = os.environ.get("REPLAY_PLANS", "*.plan.json")
PLANS = [p for p in replay.feasible_plans(PLANS_DIR)
         if p in set(glob.glob(os.path.join(PLANS_DIR, PATTERN)))]
CTRLS = (None,) + replay.CONTROLS
# a control must fail on at least this fraction of the plans
MIN_FAIL_FRACTION = {"forces_x0.2": 0.7, "drop_finger": 0.9, "all_force_1N": 0.9}


@pytest.fixture(scope="session")
def results():
    jobs = int(os.environ.get("REPLAY_JOBS", "2"))
    todo = [(p, CTRLS) for p in PLANS]
    if jobs > 1:
        import multiprocessing as mp
        with mp.Pool(jobs) as pool:
            rows = pool.map(replay._worker, todo)
    else:
        rows = [replay._worker(t) for t in todo]
    res = {}
    for p, rs in zip(PLANS, rows):
        res[replay.Plan(p).name] = {r["control"] or "nominal": r for r in rs}
    print()
    print(replay.HEADER)
    for name in res:
        for c in res[name]:
            print(replay.row(res[name][c]))
    nominal = [res[n]["nominal"]["follows"] for n in res]
    print(f"nominal: {sum(nominal)} of {len(nominal)} plans follow")
    for c in replay.CONTROLS:
        failed = sum(not res[n][c]["follows"] for n in res)
        print(f"control {c}: fails on {failed} of {len(res)} plans")
    out = os.environ.get("REPLAY_RESULTS")
    if out:
        with open(out, "w") as f:
            json.dump(res, f, indent=1)
    return res


def test_there_are_plans():
    assert PLANS, f"no feasible plan matches {PATTERN} in {PLANS_DIR}"


@pytest.mark.parametrize("path", PLANS, ids=[os.path.basename(p).replace(".plan.json", "") for p in PLANS])
def test_replay_runs(results, path):
    name = replay.Plan(path).name
    for c, r in results[name].items():
        assert not r["diverged"], f"{name} ({c}): the simulation diverged"
        assert r["sim_time"] > 0


@pytest.mark.parametrize("control", replay.CONTROLS)
def test_control_fails_on_most_plans(results, control):
    names = list(results)
    followed = [n for n in names if results[n][control]["follows"]]
    frac = 1 - len(followed) / len(names)
    assert frac >= MIN_FAIL_FRACTION[control], (
        f"control {control} fails on only {frac:.0%} of the plans; still follows: {followed}")


def test_some_control_fails_on_every_plan(results):
    bad = [n for n in results if all(results[n][c]["follows"] for c in replay.CONTROLS)]
    assert not bad, f"no control fails on {bad}"
