"""Plan a task with the graspless Python package, plot the stability along the plan (matplotlib),
and export the finger trajectories as arrays a simulator can take.

    pip install ./python matplotlib      # or: bash python/test.sh builds and tests the wheel
    python examples/python/plan_and_plot.py plans/tumble_then_slide.toml out/

Writes out/stability.png and out/trajectories.npz (time-step index k; `object_position` (K x 3, m,
world), `object_quaternion` (K x 4, w x y z), `finger_points` (K x F x 3, m, world; NaN where a
finger is not placed), `forces` (K x F, N; NaN for position-controlled fingers), `force_mode`
(K x F, True where force-controlled)).
"""

import pathlib
import sys

import numpy as np

import graspless


def main(task: str, out: str) -> int:
    plan = graspless.plan(task)
    if not plan.found:
        print(f"no plan: {plan.no_plan['reason']}: {plan.no_plan['detail']}", file=sys.stderr)
        return 1
    out_dir = pathlib.Path(out)
    out_dir.mkdir(parents=True, exist_ok=True)
    force_mode = np.array([[m == "force" for m in modes] for modes in plan.modes])
    np.savez(
        out_dir / "trajectories.npz",
        object_position=plan.positions,
        object_quaternion=plan.quaternions,
        finger_points=plan.finger_points,
        forces=plan.forces,
        force_mode=force_mode,
    )
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 3.5))
    k = np.arange(len(plan))
    ax.plot(k, plan.stability, marker="o", label="stability z (N)")
    for i, prim in enumerate(plan.primitives):
        ax.annotate(prim, (i, plan.stability[i]), fontsize=7, rotation=45)
    ax.axhline(plan.summary["min_stability"], color="grey", ls="--", lw=0.8, label="least along the plan")
    ax.set_xlabel("step")
    ax.set_ylabel("stability (R-norm, N)")
    ax.set_title(f"{plan.to_dict()['task']}: cost {plan.cost:.3f}")
    ax.legend(loc="best")
    fig.tight_layout()
    fig.savefig(out_dir / "stability.png", dpi=120)
    print(f"{len(plan)} steps: wrote {out_dir / 'stability.png'} and {out_dir / 'trajectories.npz'}")
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
