#!/usr/bin/env python3
"""Agreement of the execution model (the plans' `execution` records) with the physics replay.

Usage:
    python tools/replay/agreement.py REPLAY.json [--plans DIR] [--markdown]

REPLAY.json is what `replay.py --out` writes (nominal rows); each row's plan is read from DIR
(default: plans/ beside this folder) as NAME.plan.json.  Prints, per plan, whether the replay
follows, whether every step executes in the model and the first step the model flags; then the
counts: plans where both agree; steps the model flags that the replay fails or comes within 25% of
failing (the step's largest of pos/2%, angle/3 deg, slip/2 mm, force ratio/1.2 is at least 0.75);
steps where a failing replay first fails that the model flags.
"""
import argparse
import json
import os

NEAR = 0.75  # within 25% of a failing criterion


def closeness(step):
    """The step's largest measure over its failing threshold (1 = at the threshold)."""
    return max(step["pos"] * 100 / 2.0, step["ang"] / 3.0, step["slip"] * 1000 / 2.0,
               step["ratio"] / 1.2)


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser()
    ap.add_argument("replay")
    ap.add_argument("--plans", default=os.path.join(here, "..", "..", "plans"))
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    rows = [r for r in json.load(open(a.replay)) if r.get("control") is None]
    both_follow = both_fail = model_only = replay_only = 0
    flagged = flagged_near = first_fails = first_flagged = 0
    table = []
    for r in sorted(rows, key=lambda r: r["name"]):
        name = r["name"][:-len(".plan.json")] if r["name"].endswith(".plan.json") else r["name"]
        plan = json.load(open(os.path.join(a.plans, name + ".plan.json")))
        records = [s.get("execution") or {} for s in plan["steps"]]
        bad = [k for k, e in enumerate(records) if e.get("executes") is False]
        executes = not bad
        follows = bool(r["follows"])
        both_follow += follows and executes
        both_fail += (not follows) and (not executes)
        model_only += follows and not executes
        replay_only += executes and not follows
        per = r.get("per_step") or {}
        for k in bad:
            flagged += 1
            s = per.get(str(k))
            failed_here = r["first_fail"] is not None and r["first_fail"]["step"] <= k
            flagged_near += failed_here or (s is not None and closeness(s) >= NEAR)
        if r["first_fail"] is not None:
            first_fails += 1
            first_flagged += r["first_fail"]["step"] in bad
        first = "-"
        if bad:
            problems = records[bad[0]].get("problems") or ["?"]
            first = f"{bad[0]}: {problems[0][:60]}"
        table.append((name, "yes" if follows else "no", "yes" if executes else "no", first))
    if a.markdown:
        print("| plan | replay follows | model executes | first step the model flags |")
        print("|---|---|---|---|")
        for t in table:
            print("| " + " | ".join(t) + " |")
    else:
        for t in table:
            print(f"{t[0]:34s} {t[1]:4s} {t[2]:4s} {t[3]}")
    n = len(table)
    print(f"\n{n} plans: agree {both_follow + both_fail} (both follow {both_follow}, both fail "
          f"{both_fail}); the model flags {model_only} that the replay follows, passes "
          f"{replay_only} that the replay fails")
    print(f"steps the model flags: {flagged}, of which {flagged_near} fail or come within 25% of "
          f"failing in the replay; steps where a failing replay first fails: {first_fails}, of "
          f"which the model flags {first_flagged}")


if __name__ == "__main__":
    main()
