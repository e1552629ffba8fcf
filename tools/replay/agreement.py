#!/usr/bin/env python3
"""Agreement of the execution model (the plans' `execution` records) with the physics replay.

Usage:
    python tools/replay/agreement.py REPLAY.json [--plans DIR] [--markdown]

REPLAY.json is what `replay.py --out` writes (nominal rows); each row's plan is read from DIR
(default: plans/ beside this folder) as NAME.plan.json.  Prints, per plan, whether the replay
follows, whether every step executes in the model and the first step the model flags; then the
counts: plans where both agree; steps the model flags that the replay fails or comes within 25% of
failing (the step's largest of pos/2%, angle/3 deg, slip/2 mm, force ratio/1.2 is at least 0.75);
steps where a failing replay first fails that the model flags.  `agreement(rows, plans_dir)`
returns the same as a dict (used by test_replay.py).
"""
import argparse
import json
import os

NEAR = 0.75  # within 25% of a failing criterion
PLANS_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "plans")


def closeness(step):
    """The step's largest measure over its failing threshold (1 = at the threshold)."""
    return max(step["pos"] * 100 / 2.0, step["ang"] / 3.0, step["slip"] * 1000 / 2.0,
               step["ratio"] / 1.2)


def agreement(rows, plans_dir=PLANS_DIR):
    """Counts and a per-plan table for nominal replay rows (dicts as `replay.replay` returns)."""
    c = dict(plans=0, both_follow=0, both_fail=0, model_only=0, replay_only=0, flagged=0,
             flagged_near=0, first_fails=0, first_flagged=0)
    table = []
    for r in sorted(rows, key=lambda r: r["name"]):
        name = r["name"][:-len(".plan.json")] if r["name"].endswith(".plan.json") else r["name"]
        with open(os.path.join(plans_dir, name + ".plan.json")) as f:
            plan = json.load(f)
        records = [s.get("execution") or {} for s in plan["steps"]]
        bad = [k for k, e in enumerate(records) if e.get("executes") is False]
        executes, follows = not bad, bool(r["follows"])
        c["plans"] += 1
        c["both_follow"] += follows and executes
        c["both_fail"] += (not follows) and (not executes)
        c["model_only"] += follows and not executes
        c["replay_only"] += executes and not follows
        per = r.get("per_step") or {}
        fail = r.get("first_fail")
        for k in bad:
            c["flagged"] += 1
            s = per.get(str(k))
            c["flagged_near"] += bool((fail is not None and fail["step"] <= k)
                                      or (s is not None and closeness(s) >= NEAR))
        if fail is not None:
            c["first_fails"] += 1
            c["first_flagged"] += fail["step"] in bad
        first = "-"
        if bad:
            problems = records[bad[0]].get("problems") or ["?"]
            first = f"{bad[0]}: {problems[0][:60]}"
        table.append((name, "yes" if follows else "no", "yes" if executes else "no", first))
    c["agree"] = c["both_follow"] + c["both_fail"]
    c["table"] = table
    return c


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("replay")
    ap.add_argument("--plans", default=PLANS_DIR)
    ap.add_argument("--markdown", action="store_true")
    a = ap.parse_args()
    with open(a.replay) as f:
        rows = [r for r in json.load(f) if r.get("control") is None]
    c = agreement(rows, a.plans)
    if a.markdown:
        print("| plan | replay follows | model executes | first step the model flags |")
        print("|---|---|---|---|")
        for t in c["table"]:
            print("| " + " | ".join(t) + " |")
    else:
        for t in c["table"]:
            print(f"{t[0]:34s} {t[1]:4s} {t[2]:4s} {t[3]}")
    print(f"\n{c['plans']} plans: agree {c['agree']} (both follow {c['both_follow']}, both fail "
          f"{c['both_fail']}); the model flags {c['model_only']} that the replay follows, passes "
          f"{c['replay_only']} that the replay fails")
    print(f"steps the model flags: {c['flagged']}, of which {c['flagged_near']} fail or come "
          f"within 25% of failing in the replay; steps where a failing replay first fails: "
          f"{c['first_fails']}, of which the model flags {c['first_flagged']}")


if __name__ == "__main__":
    main()
