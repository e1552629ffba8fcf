"""Time the Python package against the command line on every task in plans/ (same machine, same
run): per task the best of 3 of `graspless.plan(task)` and of `graspless plan task -o tmp.json`
(a child process; its start-up included). Usage: python python/benches/plans.py path/to/graspless"""

import pathlib
import subprocess
import sys
import tempfile
import time

import graspless

ROOT = pathlib.Path(__file__).resolve().parents[2]


def best(f, n=3):
    t = []
    for _ in range(n):
        s = time.perf_counter()
        f()
        t.append(time.perf_counter() - s)
    return min(t)


def main(cli):
    out = pathlib.Path(tempfile.mkdtemp()) / "p.json"
    total_py = total_cli = 0.0
    print(f"{'task':<36} {'python s':>9} {'cli s':>9}")
    for task in sorted((ROOT / "plans").glob("*.toml")):
        py = best(lambda: graspless.plan(task))
        cl = best(lambda: subprocess.run([cli, "plan", str(task), "-o", str(out)], capture_output=True))
        total_py += py
        total_cli += cl
        print(f"{task.stem:<36} {py:9.3f} {cl:9.3f}")
    print(f"{'total':<36} {total_py:9.3f} {total_cli:9.3f}  (python / cli = {total_py / total_cli:.3f})")


if __name__ == "__main__":
    main(sys.argv[1])
