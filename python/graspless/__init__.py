"""graspless: finger control modes and plans for graspless manipulation.

Scenes, scripts, tasks and plans are given as file paths or as plain dicts with the file schemas
(the README and docs/design.md section 5); a dict's relative model paths start at ``base`` (default:
the current directory). Results are typed objects whose per-step numbers are NumPy arrays, and
``to_dict()`` gives the JSON of the file. Bad input raises :class:`GrasplessError` with the command
line's one-line message. The work runs in Rust with the GIL released.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence, Union

import numpy as np

from . import _native
from ._native import GrasplessError

__all__ = [
    "GrasplessError",
    "ModesResult",
    "Plan",
    "Problem",
    "modes",
    "plan",
    "run",
    "show",
    "verify",
]

PathOrDict = Union[str, "os.PathLike[str]", Dict[str, Any]]


def _plain(value: Any, field: str) -> Any:
    """A dict's value as JSON carries it: NumPy arrays and numbers become lists and Python numbers,
    paths strings; a number that is not finite is refused naming its field (JSON has no NaN, and a
    file's NaN is refused too)."""
    if isinstance(value, dict):
        return {k: _plain(v, f"{field}.{k}" if field else str(k)) for k, v in value.items()}
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if isinstance(value, (list, tuple)):
        return [_plain(v, f"{field}[{i}]") for i, v in enumerate(value)]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, os.PathLike):
        return os.fspath(value)
    if isinstance(value, float) and not math.isfinite(value):
        raise GrasplessError(f"<dict>: {field}: must be a finite number (got {value})")
    return value


def _source(value: Any, what: str, base: Optional[Union[str, "os.PathLike[str]"]] = None) -> Dict[str, Any]:
    """Keyword arguments of a native call for a path or a dict (or a Plan)."""
    if isinstance(value, Plan):
        value = value.to_dict()
    if isinstance(value, dict):
        args: Dict[str, Any] = {"json": json.dumps(_plain(value, ""), allow_nan=False)}
        if base is not None or what != "plan":
            args["base"] = os.fspath(base) if base is not None else os.getcwd()
        return args
    if isinstance(value, (str, os.PathLike)):
        return {"path": os.fspath(value)}
    raise TypeError(f"{what}: expected a file path or a dict, got {type(value).__name__}")


def _optional(values: Sequence[Optional[float]]) -> np.ndarray:
    """Floats with None as NaN (NaN marks "no value" in arrays only; files never hold NaN)."""
    return np.array([np.nan if v is None else float(v) for v in values], dtype=float)


@dataclass(frozen=True)
class ModesResult:
    """The mode determination of one scene (``graspless modes --json``)."""

    scene: str
    stable: bool
    #: The chosen mode vector ("position"/"force" per finger), or None.
    best_modes: Optional[List[str]]
    #: Its stability value (R-norm, N), or None.
    best_stability: Optional[float]
    #: Commanded normal force per finger (N; NaN for position fingers), or None.
    best_forces: Optional[np.ndarray]
    _raw: Dict[str, Any]

    @classmethod
    def _of(cls, raw: Dict[str, Any]) -> "ModesResult":
        best = raw.get("best")
        return cls(
            scene=raw["scene"],
            stable=bool(raw["stable"]),
            best_modes=None if best is None else list(best["modes"]),
            best_stability=None if best is None else best["stability"],
            best_forces=None if best is None else _optional(best["commanded_normal_forces"]),
            _raw=raw,
        )

    @property
    def combinations(self) -> List[Dict[str, Any]]:
        """Every mode vector with its status, stability and forces, in enumeration order."""
        return self._raw["combinations"]

    def to_dict(self) -> Dict[str, Any]:
        """The report as JSON data (the schema of ``graspless modes --json``)."""
        return json.loads(json.dumps(self._raw))


class Plan:
    """A plan file (``graspless-plan/3``): a found plan or a ``no_plan`` with its reason.

    Per-step arrays, step ``i`` in row ``i``: ``positions`` (N x 3, world, m), ``quaternions``
    (N x 4, w x y z), ``stability`` (N; NaN where no vector is admissible), ``forces`` (N x F
    commanded normal forces, N; NaN for position fingers), ``finger_points`` (N x F x 3, world, m).
    ``executes``: per step the execution model's verdict (True, False, or None without admissible
    modes or, in a ``graspless-plan/2`` file, without a record); the full records are in
    ``to_dict()["steps"][i]["execution"]``.
    """

    def __init__(self, raw: Dict[str, Any]):
        self._raw = raw
        steps = raw["steps"]
        fingers = max((len(s["fingers"]) for s in steps), default=0)
        self.positions = np.array([s["pose"]["position"] for s in steps], dtype=float).reshape(-1, 3)
        self.quaternions = np.array([s["pose"]["quaternion"] for s in steps], dtype=float).reshape(-1, 4)
        self.stability = _optional([s["stability"] for s in steps])
        self.forces = np.full((len(steps), fingers), np.nan)
        self.finger_points = np.full((len(steps), fingers, 3), np.nan)
        for i, s in enumerate(steps):
            for j, f in enumerate(s.get("commanded_normal_forces") or []):
                if f is not None:
                    self.forces[i, j] = f
            for j, f in enumerate(s["fingers"]):
                self.finger_points[i, j] = f["world"]
        #: Per step, the mode of each finger ("position"/"force"), or None.
        self.modes: List[Optional[List[str]]] = [s["modes"] for s in steps]
        #: Per step, the primitive of the instant (slide, rotate, tumble, pivot, relocate, rest).
        self.primitives: List[str] = [s["primitive"] for s in steps]
        #: Per step, whether it executes in the compliant execution model (None: no verdict).
        self.executes: List[Optional[bool]] = [(s.get("execution") or {}).get("executes") for s in steps]

    @property
    def status(self) -> str:
        """``found`` or ``no_plan``."""
        return self._raw["status"]

    @property
    def found(self) -> bool:
        return self.status == "found"

    @property
    def cost(self) -> Optional[float]:
        """The plan's cost (None for ``no_plan``)."""
        return self._raw["summary"]["cost"]

    @property
    def summary(self) -> Dict[str, Any]:
        """Counts, cost, bound and (``no_plan``) the reason, closest state and diagnosis."""
        return self._raw["summary"]

    @property
    def no_plan(self) -> Optional[Dict[str, Any]]:
        """``{reason: infeasible | budget, detail, closest, diagnosis}`` for a ``no_plan``."""
        return self._raw["summary"].get("no_plan")

    def __len__(self) -> int:
        return len(self._raw["steps"])

    def to_dict(self) -> Dict[str, Any]:
        """The plan file's JSON data (a copy)."""
        return json.loads(json.dumps(self._raw))

    def __repr__(self) -> str:
        return f"Plan({self._raw['task']!r}, {self.status}, {len(self)} steps, cost {self.cost})"


@dataclass(frozen=True)
class Problem:
    """One problem ``verify`` found: the field (``steps[3]``, ``plan``, ``summary``) and why."""

    field: str
    message: str


def modes(scene: PathOrDict, all: bool = False) -> ModesResult:
    """Determine the finger modes of one contact scene (``graspless modes``)."""
    args = _source(scene, "scene")
    args.pop("base", None)  # a scene has no model paths
    return ModesResult._of(json.loads(_native.modes(all=all, **args)))


def run(script: PathOrDict, base: Optional[Union[str, "os.PathLike[str]"]] = None) -> Plan:
    """Analyse a scripted motion step by step (``graspless run``)."""
    return Plan(json.loads(_native.run(**_source(script, "script", base))))


def plan(task: PathOrDict, base: Optional[Union[str, "os.PathLike[str]"]] = None) -> Plan:
    """Plan a task (``graspless plan``); a failed search is a Plan with status ``no_plan``."""
    return Plan(json.loads(_native.plan(**_source(task, "task", base))))


def verify(
    plan: Union[PathOrDict, Plan],
    task: Optional[PathOrDict] = None,
    base: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> List[Problem]:
    """Every problem of a plan, and with ``task`` of the plan against it (empty: verified)."""
    args = _source(plan, "plan")
    args.pop("base", None)
    if task is not None:
        t = _source(task, "task", base)
        args["task_path"] = t.get("path")
        args["task_json"] = t.get("json")
        args["base"] = t.get("base")
    return [Problem(**p) for p in json.loads(_native.verify(**args))]


def show(plan: Union[PathOrDict, Plan], path: Union[str, "os.PathLike[str]"]) -> None:
    """Draw a plan: ``.html`` writes the 3D viewer, ``.svg`` the storyboard."""
    args = _source(plan, "plan")
    args.pop("base", None)
    _native.show(os.fspath(path), **args)
