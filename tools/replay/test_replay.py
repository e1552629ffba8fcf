"""Replays every feasible plan in plans/ in MuJoCo, with the three controls that must fail.

    /tmp/mjvenv/bin/python -m pytest tools/replay/test_replay.py -s

Skipped when `mujoco` is not importable.  Slow (about 20 min of CPU for all the plans with their
controls); REPLAY_JOBS (default 2) replays plans in parallel, REPLAY_PLANS (a glob, default
`*.plan.json`) selects plans, REPLAY_RESULTS names a JSON file the results are written to.

Whether a nominal plan follows is recorded (printed, and written to REPLAY_RESULTS), not asserted:
many plans are expected not to execute yet.  What is asserted: every replay runs to the end without
the simulation diverging, and each control fails on most plans (forces x 0.2, the most loaded finger
removed, every finger force-controlled at 1 N); and, when every plan is replayed, that the
execution model agrees with the replay at least as well as measured (`agreement.py`: plans where
both follow or both fail, and steps the model flags that the replay fails or nearly fails), so a
change that makes the model or the plans agree less fails here.
"""

import glob
import json
import os
import sys

import pytest

pytest.importorskip("mujoco")

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import replay  # noqa: E402
import agreement  # noqa: E402

PLANS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "plans")
PATTERN = os.environ.get("REPLAY_PLANS", "*.plan.json")
PLANS = [p for p in replay.feasible_plans(PLANS_DIR)
         if p in set(glob.glob(os.path.join(PLANS_DIR, PATTERN)))]
CTRLS = (None,) + replay.CONTROLS
# the agreement measured on every plan of plans/ (48: 36 agree; 9 of the 11 steps the model flags
# fail or come within 25% of failing in the replay): at least this much
MIN_AGREE_FRACTION = 0.72
MIN_FLAGGED_NEAR_FRACTION = 0.75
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


def test_model_agrees_with_replay_at_least_as_measured(results):
    if PATTERN != "*.plan.json":
        pytest.skip("agreement is measured over every plan")
    c = agreement.agreement([results[n]["nominal"] for n in results], PLANS_DIR)
    print(f"agreement: {c['agree']} of {c['plans']} plans; flagged steps near failing "
          f"{c['flagged_near']} of {c['flagged']}")
    assert c["agree"] >= MIN_AGREE_FRACTION * c["plans"], c["table"]
    assert c["flagged_near"] >= MIN_FLAGGED_NEAR_FRACTION * c["flagged"], c["table"]
