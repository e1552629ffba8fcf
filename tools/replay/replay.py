#!/usr/bin/env python3
"""Physics replay of a graspless plan (`graspless-plan/3`) in MuJoCo.

Usage:
    python tools/replay/replay.py [PLAN.json ...] [--json] [--control NAME] [--dt SECONDS]
                                  [--slow FACTOR] [--jobs N] [--out FILE]
(no plan: every feasible plan in plans/).  Importable: `replay(path, **opts)` returns a dict.

Model (docs/design.md sections 1, 3, 5: SI units, z up, table z = 0, quaternions [w, x, y, z],
object frame origin = centre of mass):
- The object is a free body with the plan's mass and inertia about the centre of mass (body frame =
  object frame).  Its hull (object.vertices; MuJoCo takes their convex hull) is a mesh geom used
  for the finger contacts only.  Table contacts: a sphere of radius 5e-4 x size on every hull vertex
  against a plane lowered by that radius, so a vertex touches exactly when it reaches z = 0 (a convex
  hull meets a plane at vertices: these are the planner's environment contacts, one point contact
  each, and no tie-breaking between coplanar vertices as with mesh-plane collision).
- Contacts: condim 3 (no torsional friction, like the planner's point contacts), elliptic cones,
  impratio 10, 20 noslip iterations, Newton solver, implicitfast integrator, 0.25 ms step.
  solref (2 ms, 1), solimp (0.99, 0.999, 1e-3 size): penetrations stay below 0.02 % of the size in
  the replays that follow.  Stiffer contacts (solref 0.5 ms) make sliding vertex contacts chatter
  (MuJoCo's convex contact model lifts a sliding contact), which then dominates; the time constant
  is kept when --dt changes.  Friction: vertex spheres carry the table friction, the fingertips the
  finger friction, the plane and the hull 0 (MuJoCo takes the larger of the two).
- Fingers: a sphere of radius 1.5 % of the size on a carrier body with three world-axis slide joints
  and a ball joint (gravity compensated).  Every step an explicit force is applied: position finger =
  stiff PD to the planned contact point carried by the planned object pose (deflection 0.05 % of the
  size at max_normal_force, critically damped; the damping is joint damping, integrated implicitly,
  with the planned velocity fed forward, plus the carrier's m a feedforward); force finger = the same
  PD in the contact's tangent plane plus the commanded normal force along the planned inward normal
  (no stiffness along the normal).  The ball joint servoes the fingertip's orientation to the planned
  object orientation, so a finger moves rigidly with the planned object (a fingertip that only
  translated would roll/slide by r x angle on a rotating object).  The servo force (not the damping
  feed-forward) is limited to 3 x max_normal_force.  Finger-table and finger-finger contacts are off.
- Planned trajectory: between consecutive steps the object follows the screw motion of the relative
  transform (rotation about the fixed axis, translation along it), so tumbles and pivots turn about
  their edge / vertex axis.  Consecutive moving segments of one motion form a sweep timed by a
  minimum-jerk profile (peak acceleration of the hull vertices 0.02 g, at least 1 s); zero-length
  segments are 0.1 s holds.  Force commands are interpolated between the sub-step instants of a tumble
  (also a pivot's tilts, a lower); a slide, a rotation or a pivot turn keeps its start instant's
  commands.  Where the modes or (without interpolation) the forces change, the object is held at the
  instant for 0.1 s while the finger commands blend (position/force weight and force ramp).
- Start: object at the first pose, fingers at their points, force commands ramped from 0 over 0.2 s
  (0.3 s settle).  End: the last step's commands held 0.3 s.
- Relocation (step `relocate`, object at rest on a face that is stable without fingers): every force
  finger ramps to 0 N (0.2 s), each moving finger (now position-controlled) retracts 15 % of the size
  along its normal (0.3 s), travels with its contacts disabled to 15 % off its new point (0.4 s), and
  approaches (0.3 s); then all fingers blend to the relocate step's modes and forces.

Metrics (every 1 ms): position error (% of size = hull diameter) and angle error vs the planned pose at
the same time; slip = tangential travel of each finger's contact point over the object surface
(object frame) from where its contact began (summed over contact episodes); a force finger (command
> 1 % of its limit) without contact for > 50 ms is lost; finger normal forces low-passed (50 ms) over
max_normal_force; table load (low-passed) over the weight.  Verdict "follows": position error < 2 %,
angle < 3 deg, slip <= 2 mm, no force finger lost, force ratio <= 1.2 (`follows_scaled_slip`: the
same with slip <= max(2 mm, 0.2 % of size)).  At the first violation the step, phase and criterion
are recorded with a table diagnosis (planned support vertices unloaded / lifted / slid away from their
planned place, unplanned vertices touching).

Controls (`--control`): forces_x0.2 (every commanded force x 0.2), drop_finger (the finger with the
largest normal-force impulse in the nominal replay removed), all_force_1N (every finger
force-controlled at 1 N).
"""

import argparse
import glob
import json
import math
import os
import sys
import time

import numpy as np

try:
    import mujoco
except ImportError:  # the module stays importable (pytest skips)
    mujoco = None

CONTROLS = ("forces_x0.2", "drop_finger", "all_force_1N")

# Verdict thresholds.
POS_TOL = 0.02        # fraction of the object's size (hull diameter)
ANG_TOL = 3.0         # degrees
SLIP_TOL = 2.0e-3     # m, tangential travel of a fingertip on the object surface
FORCE_RATIO_TOL = 1.2 # sustained finger normal force / max_normal_force
LOST_TIME = 0.05      # s without contact for a force finger to count as lost

# ----------------------------------------------------------------------------------------------
# Rotations


def quat_to_mat(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])


def mat_to_quat(R):
    q = np.empty(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R).ravel())
    return q


def rot_log(R):
    """Axis-angle vector of a rotation matrix (robust near 0 and pi)."""
    c = max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0))
    th = math.acos(c)
    if th < 1e-9:
        return np.zeros(3)
    if th > math.pi - 1e-4:
        # axis from the symmetric part
        B = (R + np.eye(3)) / 2.0
        i = int(np.argmax(np.diag(B)))
        u = B[:, i] / math.sqrt(max(B[i, i], 1e-300))
        # sign from the antisymmetric part (if any)
        w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
        if np.dot(w, u) < 0:
            u = -u
        return u / np.linalg.norm(u) * th
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w / (2.0 * math.sin(th)) * th


def rot_exp(v):
    th = np.linalg.norm(v)
    if th < 1e-12:
        return np.eye(3)
    u = v / th
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + math.sin(th) * K + (1 - math.cos(th)) * K @ K


def quats_to_mats(q):
    """Rotation matrices of an (n, 4) array of unit quaternions [w, x, y, z]."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    R = np.empty((len(q), 3, 3))
    R[:, 0, 0] = 1 - 2 * (y * y + z * z)
    R[:, 0, 1] = 2 * (x * y - w * z)
    R[:, 0, 2] = 2 * (x * z + w * y)
    R[:, 1, 0] = 2 * (x * y + w * z)
    R[:, 1, 1] = 1 - 2 * (x * x + z * z)
    R[:, 1, 2] = 2 * (y * z - w * x)
    R[:, 2, 0] = 2 * (x * z - w * y)
    R[:, 2, 1] = 2 * (y * z + w * x)
    R[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return R


def quat_err(qt, qs):
    """World-frame rotation vector taking orientation qs to qt, for (n, 4) arrays (qt (4,))."""
    w1, v1 = qt[0], qt[1:]
    w2, v2 = qs[:, 0], -qs[:, 1:]          # conj(qs)
    w = w1 * w2 - v2 @ v1
    v = w1 * v2 + w2[:, None] * v1[None, :] + np.cross(v1[None, :], v2)
    sgn = np.where(w < 0, -1.0, 1.0)
    w, v = w * sgn, v * sgn[:, None]
    nv = np.linalg.norm(v, axis=1)
    ang = 2.0 * np.arctan2(nv, w)
    scale = np.where(nv > 1e-12, ang / np.maximum(nv, 1e-300), 2.0)
    return v * scale[:, None]


def rot_angle_deg(R):
    c = max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0))
    return math.degrees(math.acos(c))


class Screw:
    """The screw motion taking pose (R0, p0) to (R1, p1): rotation about a fixed world axis plus a
    translation along it (a pure translation when there is no rotation)."""

    def __init__(self, R0, p0, R1, p1):
        self.R0, self.p0 = R0, p0
        Rrel = R1 @ R0.T
        self.omega = rot_log(Rrel)            # world axis * angle
        th = np.linalg.norm(self.omega)
        self.theta = th
        t = p1 - Rrel @ p0                    # x -> Rrel x + t
        if th < 1e-10:
            self.u = None
            self.t = t
            self.c = np.zeros(3)
            self.d = 0.0
        else:
            u = self.omega / th
            self.u = u
            self.d = float(np.dot(t, u))
            # (I - Rrel) c = t - d u, c perpendicular to u
            A = np.vstack([np.eye(3) - Rrel, u[None, :]])
            b = np.concatenate([t - self.d * u, [0.0]])
            self.c = np.linalg.lstsq(A, b, rcond=None)[0]

    def at(self, s):
        if self.u is None:
            return self.R0, self.p0 + s * self.t
        Rs = rot_exp(self.omega * s)
        p = Rs @ (self.p0 - self.c) + self.c + s * self.d * self.u
        return Rs @ self.R0, p


def smooth(tau):
    """Minimum-jerk time scaling 0 -> 1 (zero velocity and acceleration at both ends)."""
    tau = min(1.0, max(0.0, tau))
    return tau ** 3 * (10 - 15 * tau + 6 * tau * tau)


# ----------------------------------------------------------------------------------------------
# Plan


class Plan:
    def __init__(self, path):
        with open(path) as f:
            d = json.load(f)
        self.path = path
        self.name = os.path.basename(path).replace(".plan.json", "")
        self.raw = d
        self.status = d.get("status")
        if self.status != "found":
            return
        o = d["object"]
        self.mass = float(o["mass"])
        self.inertia = np.array(o["inertia"], dtype=float)
        self.verts = np.array(o["vertices"], dtype=float)
        diffs = self.verts[:, None, :] - self.verts[None, :, :]
        self.size = float(np.sqrt((diffs ** 2).sum(-1)).max())
        a = d["analysis"]
        self.g = float(a["gravity"])
        self.mu_table = float(a["table_friction"])
        self.mu_finger = float(a["finger_friction"])
        self.steps = d["steps"]
        self.R = [quat_to_mat(np.array(s["pose"]["quaternion"], float)) for s in self.steps]
        self.p = [np.array(s["pose"]["position"], float) for s in self.steps]
        self.nf = len(self.steps[0]["fingers"])
        self.fmax = [float(f["max_normal_force"]) for f in self.steps[0]["scene"]["fingers"]]
        for s in self.steps:
            if len(s["fingers"]) != self.nf:
                raise ValueError("finger count changes along the plan")

    def finger_points(self, j):
        s = self.steps[j]
        P = np.array([f["point"] for f in s["fingers"]], float)
        N = np.array([f["normal"] for f in s["fingers"]], float)
        N /= np.linalg.norm(N, axis=1, keepdims=True)
        return P, N

    def modes(self, j, control=None):
        s = self.steps[j]
        if control == "all_force_1N":
            return np.zeros(self.nf), np.ones(self.nf)
        alpha = np.array([0.0 if m == "force" else 1.0 for m in s["modes"] or ["position"] * self.nf])
        f = np.array([0.0 if c is None else float(c) for c in s["commanded_normal_forces"]])
        if control == "forces_x0.2":
            f = 0.2 * f
        return alpha, f


# ----------------------------------------------------------------------------------------------
# Timeline: a list of phases, each giving at a time the planned object pose and per-finger commands


class Cmd:
    __slots__ = ("R", "p", "step", "P", "N", "alpha", "f", "off", "enabled", "kind", "moving")


class Timeline:
    def __init__(self, plan, opts):
        self.plan = plan
        self.phases = []   # (t0, t1, fn(t)->Cmd, kind, step)
        self.t = 0.0
        self.opts = opts
        self._build()

    def add(self, dur, fn, kind, step):
        self.phases.append((self.t, self.t + dur, fn, kind, step))
        self.t += dur

    def _disp(self, j):
        """Largest hull-vertex displacement of segment j -> j+1 (path measure)."""
        pl = self.plan
        sc = Screw(pl.R[j], pl.p[j], pl.R[j + 1], pl.p[j + 1])
        best = 0.0
        prev = None
        for s in np.linspace(0, 1, 9):
            R, p = sc.at(s)
            X = pl.verts @ R.T + p
            if prev is not None:
                best += float(np.linalg.norm(X - prev, axis=1).max())
            prev = X
        return best, sc

    def _build(self):
        pl, o = self.plan, self.opts
        ctrl = o["control"]
        nsteps = len(pl.steps)
        amax = o["amax_g"] * pl.g * o["slowdown"] ** -2
        tmin = o["tmin"] * o["slowdown"]
        t_hold = 0.1 * o["slowdown"]
        t_tr = 0.1 * o["slowdown"]

        def mk(R, p, step, P, N, alpha, f, off=None, enabled=None, kind="", moving=None):
            c = Cmd()
            c.moving = np.zeros(pl.nf, bool) if moving is None else moving
            c.R, c.p, c.step, c.P, c.N, c.alpha, c.f = R, p, step, P, N, alpha, f
            c.off = np.zeros((pl.nf, 3)) if off is None else off
            c.enabled = np.ones(pl.nf, bool) if enabled is None else enabled
            c.kind = kind
            return c

        # settle at the first pose
        P0, N0 = pl.finger_points(0)
        a0, f0 = pl.modes(0, ctrl)
        R0, p0 = pl.R[0], pl.p[0]
        t_settle = o["settle"]

        def settle(t, t0):
            w = smooth((t - t0) / (0.7 * t_settle))
            return mk(R0, p0, 0, P0, N0, a0, f0 * w, kind="settle")
        self.add(t_settle, settle, "settle", 0)

        segs = [self._disp(j) for j in range(nsteps - 1)]
        j = 0
        while j < nsteps - 1:
            # a sweep: consecutive moving segments of one motion without mode / finger changes
            D, sc = segs[j]
            if D < 1e-6 * pl.size:
                self._hold(j, t_hold, mk)
                j += 1
                self._instant(j, t_tr, mk)
                continue
            k = j
            group = [j]
            while k + 1 < nsteps - 1:
                nxt = k + 1
                same_motion = pl.steps[nxt]["motion"]["index"] == pl.steps[j]["motion"]["index"]
                if not same_motion or segs[nxt][0] < 1e-6 * pl.size or self._changes(nxt):
                    break
                group.append(nxt)
                k = nxt
            lengths = np.array([segs[g][0] for g in group])
            total = float(lengths.sum())
            dur = max(tmin, math.sqrt(5.7735 * total / amax))
            cum = np.concatenate([[0.0], np.cumsum(lengths)]) / total
            self.add(dur, self._sweep_fn(group, cum, segs, mk, dur), "move", group[0])
            j = group[-1] + 1
            self._instant(j, t_tr, mk)
        # final rest
        jl = nsteps - 1
        P, N = pl.finger_points(jl)
        a, f = pl.modes(jl, ctrl)
        self.add(o["final"], lambda t, t0: mk(pl.R[jl], pl.p[jl], jl, P, N, a, f, kind="final"), "final", jl)

    def _ramp(self, j):
        """Are the force commands interpolated along segment j -> j + 1?  Only between the
        sub-step instants of one tumble (also a pivot's tilts, a lower), where the contact
        configuration changes continuously.  A slide, a rotation or a pivot turn keeps its
        start instant's commands (its configuration does not change along the motion)."""
        pl = self.plan
        return (j + 1 < len(pl.steps)
                and pl.steps[j]["motion"]["index"] == pl.steps[j + 1]["motion"]["index"]
                and pl.steps[j]["primitive"] == "tumble")

    def _changes(self, j):
        """Does instant j change the fingers, the modes, or (without a ramp) the forces?"""
        pl = self.plan
        Pa, _ = pl.finger_points(j - 1)
        Pb, _ = pl.finger_points(j)
        if np.abs(Pa - Pb).max() > 1e-12:
            return True
        aa, fa = pl.modes(j - 1, self.opts["control"])
        ab, fb = pl.modes(j, self.opts["control"])
        if np.any(aa != ab):
            return True
        return (not self._ramp(j - 1)) and bool(np.any(np.abs(fa - fb) > 1e-9))

    def _seg_cmd(self, j, s, sc, mk):
        pl = self.plan
        R, p = sc.at(s)
        P, N = pl.finger_points(j)
        a, f = pl.modes(j, self.opts["control"])
        a1, f1 = pl.modes(j + 1, self.opts["control"])
        same = (a == 0) & (a1 == 0) & np.all(np.abs(pl.finger_points(j + 1)[0] - P) < 1e-12, axis=1)
        same &= self._ramp(j)
        fs = np.where(same, (1 - s) * f + s * f1, f)
        return mk(R, p, j, P, N, a, fs, kind=pl.steps[j]["primitive"])

    def _sweep_fn(self, group, cum, segs, mk, dur):
        def fn(t, t0):
            u = smooth((t - t0) / dur)
            i = int(np.searchsorted(cum, u, side="right") - 1)
            i = min(max(i, 0), len(group) - 1)
            w = cum[i + 1] - cum[i]
            s = (u - cum[i]) / w if w > 0 else 1.0
            j = group[i]
            return self._seg_cmd(j, min(1.0, max(0.0, s)), segs[j][1], mk)
        return fn

    def _hold(self, j, dur, mk):
        pl = self.plan
        sc = Screw(pl.R[j], pl.p[j], pl.R[j], pl.p[j])
        self.add(dur, lambda t, t0: self._seg_cmd(j, smooth((t - t0) / dur), sc, mk), "hold", j)

    def _instant(self, j, dur, mk):
        """Arrival at instant j: relocate fingers, or blend the modes if they change."""
        pl = self.plan
        ctrl = self.opts["control"]
        if j >= len(pl.steps) or not self._changes(j):
            return
        Pa, Na = pl.finger_points(j - 1)
        Pb, Nb = pl.finger_points(j)
        aa, fa = pl.modes(j - 1, ctrl)
        ab, fb = pl.modes(j, ctrl)
        # forces at the end of segment j - 1 (ramped to step j's where both are force fingers)
        same_pt = np.all(np.abs(Pa - Pb) < 1e-12, axis=1)
        fend = np.where((aa == 0) & (ab == 0) & same_pt & self._ramp(j - 1), fb, fa)
        R, p = pl.R[j], pl.p[j]
        sl = self.opts["slowdown"]
        moving = ~same_pt
        if moving.any():
            S = pl.size
            lift = 0.15 * S
            # release: every force finger ramps to 0 N (the object rests stably without fingers,
            # which a relocation requires), the moving fingers become position fingers
            def release(t, t0, d=0.2 * sl, Pa=Pa, Na=Na, aa=aa, fend=fend):
                w = smooth((t - t0) / d)
                return mk(R, p, j, Pa, Na, aa, (1 - w) * fend, kind="relocate", moving=moving)
            self.add(0.2 * sl, release, "relocate", j)
            a_pos = np.where(moving, 1.0, aa)
            f_rel = np.zeros_like(fend)

            def retract(t, t0, d=0.3 * sl, Pa=Pa, Na=Na, a_pos=a_pos, f_rel=f_rel):
                w = smooth((t - t0) / d)
                off = -(Na @ R.T) * (lift * w) * moving[:, None]
                return mk(R, p, j, Pa, Na, a_pos, f_rel, off=off, kind="relocate", moving=moving)
            self.add(0.3 * sl, retract, "relocate", j)

            def transit(t, t0, d=0.4 * sl, Pa=Pa, Na=Na, a_pos=a_pos, f_rel=f_rel):
                w = smooth((t - t0) / d)
                xa = (Pa - pl.finger_radius * Na) @ R.T + p - (Na @ R.T) * lift
                xb = (Pb - pl.finger_radius * Nb) @ R.T + p - (Nb @ R.T) * lift
                x = (1 - w) * xa + w * xb
                # express as an offset from the new point's carrier target
                off = x - ((Pb - pl.finger_radius * Nb) @ R.T + p)
                P = np.where(moving[:, None], Pb, Pa)
                N = np.where(moving[:, None], Nb, Na)
                off = np.where(moving[:, None], off, 0.0)
                en = ~moving
                return mk(R, p, j, P, N, a_pos, f_rel, off=off, enabled=en, kind="relocate", moving=moving)
            self.add(0.4 * sl, transit, "transit", j)

            def approach(t, t0, d=0.3 * sl, Pa=Pa, Na=Na, a_pos=a_pos, f_rel=f_rel):
                w = smooth((t - t0) / d)
                off = -(Nb @ R.T) * (lift * (1 - w)) * moving[:, None]
                P = np.where(moving[:, None], Pb, Pa)
                N = np.where(moving[:, None], Nb, Na)
                return mk(R, p, j, P, N, a_pos, f_rel, off=off, kind="relocate", moving=moving)
            self.add(0.3 * sl, approach, "approach", j)
            aa, fend = a_pos, f_rel
            Pa, Na = Pb, Nb

        def blend(t, t0, aa=aa, fend=fend):
            w = smooth((t - t0) / dur)
            return mk(R, p, j, Pb, Nb, (1 - w) * aa + w * ab, (1 - w) * fend + w * fb, kind="switch")
        self.add(dur, blend, "switch", j)

    def at(self, t):
        if not hasattr(self, "_ends"):
            self._ends = np.array([ph[1] for ph in self.phases])
        i = int(np.searchsorted(self._ends, t, side="right"))
        if i >= len(self.phases):
            t0, t1, fn, kind, step = self.phases[-1]
            return fn(t1, t0), kind
        t0, t1, fn, kind, step = self.phases[i]
        return fn(t, t0), kind


# ----------------------------------------------------------------------------------------------
# Model


def build_model(plan, opts):
    S = plan.size
    dt = opts["dt"]
    rf = plan.finger_radius
    rv = 5e-4 * S
    # contact time constant, kept when dt changes: 20 x the nominal 0.25 ms step.  Stiffer
    # (2 ms and below) makes sliding contacts chatter (MuJoCo's convex contact model lifts a sliding
    # contact); the penetration stays in the micrometres (g tau^2 (1 - d)).
    tc = opts["contact_tc"]
    solref = f"{tc} 1"
    solimp = f"0.99 0.999 {1e-3 * S}"
    I = plan.inertia
    verts = " ".join(f"{v:.17g}" for v in plan.verts.ravel())
    vspheres = "\n".join(
        f'<geom name="v{i}" type="sphere" size="{rv}" pos="{v[0]:.17g} {v[1]:.17g} {v[2]:.17g}" '
        f'contype="0" conaffinity="1" friction="{plan.mu_table} 0 0" condim="3" '
        f'solref="{solref}" solimp="{solimp}" group="3"/>'
        for i, v in enumerate(plan.verts))
    fingers = []
    for i in range(plan.nf):
        fingers.append(f"""
    <body name="carrier{i}" pos="0 0 0" gravcomp="1">
      <inertial pos="0 0 0" mass="{plan.carrier_mass[i]:.9g}" diaginertia="{plan.tip_inertia[i]:.9g} {plan.tip_inertia[i]:.9g} {plan.tip_inertia[i]:.9g}"/>
      <joint name="f{i}x" type="slide" axis="1 0 0" damping="{plan.carrier_damp[i]:.9g}"/>
      <joint name="f{i}y" type="slide" axis="0 1 0" damping="{plan.carrier_damp[i]:.9g}"/>
      <joint name="f{i}z" type="slide" axis="0 0 1" damping="{plan.carrier_damp[i]:.9g}"/>
      <joint name="f{i}r" type="ball" damping="{plan.tip_rdamp[i]:.9g}"/>
      <geom name="finger{i}" type="sphere" size="{rf}" contype="2" conaffinity="0"
            friction="{plan.mu_finger} 0 0" condim="3" solref="{solref}" solimp="{solimp}"
            rgba="0.9 0.2 0.2 1"/>
    </body>""")
    g = plan.g
    xml = f"""
<mujoco model="{plan.name}">
  <compiler angle="radian"/>
  <option timestep="{dt}" gravity="0 0 {-g}" cone="elliptic" impratio="{opts['impratio']}"
          noslip_iterations="{opts['noslip']}" iterations="200" tolerance="1e-10"
          integrator="implicitfast" solver="Newton">
    <flag energy="disable"/>
  </option>
  <size memory="64M"/>
  <asset><mesh name="hull" vertex="{verts}"/></asset>
  <worldbody>
    <geom name="table" type="plane" size="0 0 1" pos="0 0 {-rv}" contype="1" conaffinity="0"
          friction="0 0 0" condim="3" solref="{solref}" solimp="{solimp}"/>
    <body name="object" pos="0 0 0">
      <freejoint name="obj"/>
      <inertial pos="0 0 0" mass="{plan.mass}" fullinertia="{I[0,0]} {I[1,1]} {I[2,2]} {I[0,1]} {I[0,2]} {I[1,2]}"/>
      <geom name="hull" type="mesh" mesh="hull" contype="0" conaffinity="2" friction="0 0 0"
            condim="3" solref="{solref}" solimp="{solimp}" rgba="0.6 0.6 0.8 1" mass="0"/>
      {vspheres}
    </body>
    {''.join(fingers)}
  </worldbody>
</mujoco>"""
    return mujoco.MjModel.from_xml_string(xml), xml


# ----------------------------------------------------------------------------------------------
# Replay


def default_opts(**kw):
    o = dict(dt=2.5e-4, contact_tc=2e-3, tip_scale=10.0, finger_radius=0.015, servo_deflection=5e-4,
             force_tangential=1.0, slowdown=1.0, amax_g=0.02, tmin=1.0, settle=0.3, final=0.3,
             impratio=10, noslip=20, control=None, drop=None, metric_dt=1e-3,
             record=False)
    o.update(kw)
    return o


def replay(path_or_plan, **kw):
    opts = default_opts(**kw)
    if mujoco is None:
        raise RuntimeError("mujoco is not installed")
    plan = path_or_plan if isinstance(path_or_plan, Plan) else Plan(path_or_plan)
    if plan.status != "found":
        return {"name": plan.name, "status": plan.status, "skipped": True}
    S = plan.size
    plan.finger_radius = opts["finger_radius"] * S
    # servo: deflection of 0.05 % of the size at the finger's force limit
    dt0 = 2.5e-4
    kp = np.array([fm / (opts["servo_deflection"] * S) for fm in plan.fmax])
    omega = 0.3 / dt0
    mc = np.maximum(kp / omega ** 2, 1e-3)
    damp = 2.0 * np.sqrt(kp * mc)
    plan.carrier_mass, plan.carrier_damp = mc, damp
    # the fingertip's orientation is servoed to the planned object orientation (a fingertip that
    # only translates would slide by r * angle on a rotating object)
    Itip = 0.4 * mc * plan.finger_radius ** 2 * opts["tip_scale"]
    kr = Itip * omega ** 2
    plan.tip_inertia, plan.tip_rdamp = Itip, 2.0 * Itip * omega

    t_wall = time.time()
    model, xml = build_model(plan, opts)
    data = mujoco.MjData(model)
    tl = Timeline(plan, opts)
    T = tl.t
    dt = opts["dt"]
    nstep = int(math.ceil(T / dt)) + 1

    obj_q = model.jnt_qposadr[model.joint("obj").id]
    obj_v = model.jnt_dofadr[model.joint("obj").id]
    cq = np.array([[model.jnt_qposadr[model.joint(f"f{i}{a}").id] for a in "xyz"] for i in range(plan.nf)])
    cv = np.array([[model.jnt_dofadr[model.joint(f"f{i}{a}").id] for a in "xyz"] for i in range(plan.nf)])
    bq = np.array([model.jnt_qposadr[model.joint(f"f{i}r").id] for i in range(plan.nf)])
    bv = np.array([model.jnt_dofadr[model.joint(f"f{i}r").id] for i in range(plan.nf)])
    fg = np.array([model.geom(f"finger{i}").id for i in range(plan.nf)])
    hull_g = model.geom("hull").id
    vg0 = model.geom("v0").id
    nv_obj = len(plan.verts)
    rf = plan.finger_radius

    # commanded trajectory on the step grid
    ts = np.arange(nstep) * dt
    tgt = np.zeros((nstep, plan.nf, 3))
    nw = np.zeros((nstep, plan.nf, 3))
    alpha = np.zeros((nstep, plan.nf))
    fcmd = np.zeros((nstep, plan.nf))
    enabled = np.zeros((nstep, plan.nf), bool)
    moving = np.zeros((nstep, plan.nf), bool)
    Rp = np.zeros((nstep, 3, 3))
    pp = np.zeros((nstep, 3))
    stepi = np.zeros(nstep, int)
    kinds = []
    kind_id = {}
    kindi = np.zeros(nstep, int)
    Pobj = np.zeros((nstep, plan.nf, 3))
    Nobj = np.zeros((nstep, plan.nf, 3))
    for k, t in enumerate(ts):
        c, kind = tl.at(t)
        Rp[k], pp[k] = c.R, c.p
        C = c.P - rf * c.N
        tgt[k] = C @ c.R.T + c.p + c.off
        nw[k] = c.N @ c.R.T
        alpha[k] = c.alpha
        fcmd[k] = c.f
        enabled[k] = c.enabled
        moving[k] = c.moving
        stepi[k] = c.step
        Pobj[k], Nobj[k] = c.P, c.N
        if kind not in kind_id:
            kind_id[kind] = len(kinds)
            kinds.append(kind)
        kindi[k] = kind_id[kind]
    # planned angular velocity (world) for the fingertip orientation servo
    wt = np.zeros((nstep, 3))
    for k in range(nstep - 1):
        wt[k] = rot_log(Rp[k + 1] @ Rp[k].T) / dt
    wt[-1] = wt[-2] if nstep > 1 else 0.0
    qt = np.array([mat_to_quat(R) for R in Rp])
    alt = np.gradient(wt, dt, axis=0)
    vt = np.gradient(tgt, dt, axis=0)
    at_ = np.gradient(vt, dt, axis=0)
    drop = opts.get("drop")
    if drop is not None:
        enabled[:, drop] = False

    # initial state
    data.qpos[obj_q:obj_q + 3] = pp[0]
    data.qpos[obj_q + 3:obj_q + 7] = mat_to_quat(Rp[0])
    for i in range(plan.nf):
        data.qpos[cq[i]] = tgt[0, i] if drop != i else tgt[0, i] - nw[0, i] * 0.3 * S
        data.qpos[bq[i]:bq[i] + 4] = qt[0]
    mujoco.mj_forward(model, data)

    Mg = plan.mass * plan.g
    kp_ = kp[:, None]
    mc_ = mc[:, None]
    dmp = damp[:, None]
    cur_en = np.ones(plan.nf, bool)
    metric_every = max(1, int(round(opts["metric_dt"] / dt)))
    mdt = metric_every * dt
    filt_tau = 0.05
    beta = mdt / (filt_tau + mdt)

    # metric state
    fn_filt = np.zeros(plan.nf)
    vload_f = np.zeros(nv_obj)
    slip_ref = [None] * plan.nf
    slip_done = np.zeros(plan.nf)
    slip_cur = np.zeros(plan.nf)
    gap = np.zeros(plan.nf)
    contact_off_time = np.zeros(plan.nf)
    res = dict(max_pos_err=0.0, max_ang=0.0, max_slip=np.zeros(plan.nf), max_force_ratio=np.zeros(plan.nf),
               lost=np.zeros(plan.nf, bool), table_load_min=np.inf, table_load_max=0.0,
               max_pen=0.0, first_fail=None, finger_impulse=np.zeros(plan.nf))
    per_step = {}
    rec = [] if opts["record"] else None
    nan = False

    qfrc = data.qfrc_applied
    fmax_arr = np.array(plan.fmax)
    kft = opts["force_tangential"]  # tangential stiffness of force fingers (x the position servo's)
    fclamp = 3.0 * fmax_arr
    _err = np.zeros(3)
    _qc = np.zeros(4)
    _wl = np.zeros(3)
    _al = np.zeros(3)
    bqi = bq[:, None] + np.arange(4)[None, :]
    bvi = bv[:, None] + np.arange(3)[None, :]
    kr_ = kr[:, None]
    rd_ = plan.tip_rdamp[:, None]
    for k in range(nstep - 1):
        en = enabled[k]
        if np.any(en != cur_en):
            for i in range(plan.nf):
                model.geom_contype[fg[i]] = 2 if en[i] else 0
            cur_en = en.copy()
        x = data.qpos[cq]
        e = tgt[k] - x
        n = nw[k]
        base = dmp * vt[k] + mc_ * at_[k]
        Fp = kp_ * e
        en_ = (e * n).sum(1, keepdims=True)
        Ff = kft * kp_ * (e - en_ * n) + fcmd[k][:, None] * n
        a = alpha[k][:, None]
        Fs = a * Fp + (1 - a) * Ff
        # actuator limit on the servo force: 3 x the finger's force limit (a real finger cannot
        # push harder); the damping compensation D v_t and the carrier's m a_t are not limited
        Fn = np.sqrt((Fs * Fs).sum(1))
        over = Fn > fclamp
        if over.any():
            Fs[over] *= (fclamp[over] / Fn[over])[:, None]
        F = base + Fs
        if drop is not None:
            F[drop] = dmp[drop, 0] * vt[k, drop] + kp[drop] * (tgt[k, drop] - nw[k, drop] * 0.3 * S - x[drop])
        qfrc[cv.ravel()] = F.ravel()
        # fingertip orientation servo (ball joint: velocity and torque in the tip frame)
        qtk = qt[k]
        wtk = wt[k]
        atk = alt[k]
        for i in range(plan.nf):
            qs = data.qpos[bq[i]:bq[i] + 4]
            mujoco.mju_subQuat(_err, qtk, qs)          # local-frame rotation vector qs -> qt
            mujoco.mju_negQuat(_qc, qs)
            mujoco.mju_rotVecQuat(_wl, wtk, _qc)       # planned angular velocity, local frame
            mujoco.mju_rotVecQuat(_al, atk, _qc)
            qfrc[bv[i]:bv[i] + 3] = kr[i] * _err + plan.tip_rdamp[i] * _wl + Itip[i] * _al
        mujoco.mj_step(model, data)
        if not np.all(np.isfinite(data.qpos)):
            nan = True
            break
        if (k + 1) % metric_every:
            continue
        kk = k + 1
        t = ts[kk]
        # object pose error
        po = data.qpos[obj_q:obj_q + 3].copy()
        Ro = data.xmat[model.body("object").id].reshape(3, 3).copy()
        perr = float(np.linalg.norm(po - pp[kk]) / S)
        aerr = rot_angle_deg(Ro @ Rp[kk].T)
        # contacts
        ncon = data.ncon
        ffn = np.zeros(plan.nf)
        fin_contact = np.zeros(plan.nf, bool)
        cpos = np.zeros((plan.nf, 3))
        vload = np.zeros(nv_obj)
        if ncon:
            con = data.contact
            g1 = con.geom1[:ncon]
            g2 = con.geom2[:ncon]
            adr = con.efc_address[:ncon]
            dist = con.dist[:ncon]
            for ci in range(ncon):
                if adr[ci] < 0:
                    continue
                a1, a2 = g1[ci], g2[ci]
                fnrm = data.efc_force[adr[ci]]
                res["max_pen"] = max(res["max_pen"], -float(dist[ci]))
                other = a2 if a1 == hull_g else (a1 if a2 == hull_g else -1)
                if other >= 0:
                    ii = int(np.where(fg == other)[0][0])
                    ffn[ii] += fnrm
                    cpos[ii] = con.pos[ci]
                    if fnrm > 0 or dist[ci] < 1e-4 * S:
                        fin_contact[ii] = True
                else:
                    vg = a2 if a1 == 0 else a1
                    vi = vg - vg0
                    if 0 <= vi < nv_obj:
                        vload[vi] += fnrm
        # table loads low-pass filtered like the finger forces (sliding contacts chatter)
        vload_f = (1 - beta) * vload_f + beta * vload
        vload = vload_f
        tload = vload.sum() / Mg
        phase_kind = kinds[kindi[kk]]
        active = enabled[kk] & (phase_kind != "settle" or t > 0.7 * opts["settle"])
        if drop is not None:
            active[drop] = False
        fn_filt = (1 - beta) * fn_filt + beta * ffn
        res["finger_impulse"] += ffn * mdt
        # slip: travel of the contact point over the object surface (object frame, tangential),
        # from where the contact began
        ref_ok = active & ~moving[kk]
        for i in range(plan.nf):
            touching = ref_ok[i] and fin_contact[i]
            if touching:
                gap[i] = 0.0
                mo = (cpos[i] - po) @ Ro
                if slip_ref[i] is None:
                    slip_ref[i] = (mo, Nobj[kk, i].copy())
                mo0, nob = slip_ref[i]
                dv = mo - mo0
                slip_cur[i] = np.linalg.norm(dv - np.dot(dv, nob) * nob)
            else:
                gap[i] += mdt
                if (gap[i] > 0.02 or not ref_ok[i]) and slip_ref[i] is not None:
                    slip_done[i] += slip_cur[i]
                    slip_cur[i] = 0.0
                    slip_ref[i] = None
        slip = slip_done + slip_cur
        # lost force fingers (mostly force-controlled, commanded > 0)
        forcey = (alpha[kk] < 0.5) & (fcmd[kk] > 0.01 * fmax_arr) & ref_ok & (t > opts["settle"])
        contact_off_time = np.where(forcey & ~fin_contact, contact_off_time + mdt, 0.0)
        lost_now = contact_off_time > LOST_TIME
        ratio = fn_filt / np.array(plan.fmax)
        ratio_now = np.where(ref_ok, ratio, 0.0)

        res["max_pos_err"] = max(res["max_pos_err"], perr)
        res["max_ang"] = max(res["max_ang"], aerr)
        res["max_slip"] = np.maximum(res["max_slip"], slip)
        res["max_force_ratio"] = np.maximum(res["max_force_ratio"], ratio_now)
        res["lost"] |= lost_now
        if t > opts["settle"]:
            res["table_load_min"] = min(res["table_load_min"], tload)
            res["table_load_max"] = max(res["table_load_max"], tload)
        st = int(stepi[kk])
        ps = per_step.setdefault(st, dict(pos=0.0, ang=0.0, slip=0.0, ratio=0.0))
        ps["pos"] = max(ps["pos"], perr)
        ps["ang"] = max(ps["ang"], aerr)
        ps["slip"] = max(ps["slip"], float(slip.max()))
        ps["ratio"] = max(ps["ratio"], float(ratio_now.max()))
        if rec is not None:
            rec.append(dict(t=float(t), step=st, kind=phase_kind, pos=perr, ang=aerr, slip=slip.tolist(),
                            fn=ffn.tolist(), fcmd=fcmd[kk].tolist(), alpha=alpha[kk].tolist(),
                            tload=float(tload), vload=vload.tolist()))
        if res["first_fail"] is None:
            why = []
            if perr > POS_TOL:
                why.append(f"pos_err {100 * perr:.1f}%")
            if aerr > ANG_TOL:
                why.append(f"angle {aerr:.1f}deg")
            for i in range(plan.nf):
                if slip[i] > SLIP_TOL:
                    why.append(f"finger{i} slip {1e3 * slip[i]:.1f}mm")
                if lost_now[i]:
                    why.append(f"force finger{i} lost contact")
                if ratio_now[i] > FORCE_RATIO_TOL:
                    why.append(f"finger{i}({'P' if alpha[kk, i] > 0.5 else 'F'}) force {ratio_now[i]:.2f}x limit")
            if why:
                res["first_fail"] = dict(t=float(t), step=st, primitive=plan.steps[st]["primitive"],
                                         phase=phase_kind, why=why,
                                         table=_table_diag(plan, st, po, Ro, Rp[kk], pp[kk], vload, Mg,
                                                           data, model, obj_v))
    if nan:
        res["first_fail"] = res["first_fail"] or dict(t=float(ts[k]), step=int(stepi[k]),
                                                      primitive=plan.steps[int(stepi[k])]["primitive"],
                                                      phase="", why=["simulation diverged"], table="")
    max_slip = float(res["max_slip"].max()) if plan.nf else 0.0
    max_ratio = float(res["max_force_ratio"].max()) if plan.nf else 0.0
    follows = (not nan and res["max_pos_err"] < POS_TOL and res["max_ang"] < ANG_TOL and max_slip <= SLIP_TOL
               and not res["lost"].any() and max_ratio <= FORCE_RATIO_TOL)
    # the same verdict with the slip tolerance scaled with the object (max(2 mm, 0.2 % of size)):
    # 2 mm is 2.3 % of the smallest plan object and 0.06 % of the largest
    follows_scaled = (not nan and res["max_pos_err"] < POS_TOL and res["max_ang"] < ANG_TOL
                      and max_slip <= max(SLIP_TOL, 2e-3 * S) and not res["lost"].any()
                      and max_ratio <= FORCE_RATIO_TOL)
    out = dict(name=plan.name, status="found", control=opts["control"], dt=dt, slowdown=opts["slowdown"],
               follows=bool(follows), follows_scaled_slip=bool(follows_scaled), size=S, sim_time=float(T), wall=time.time() - t_wall,
               max_pos_err_pct=100 * res["max_pos_err"], max_angle_deg=res["max_ang"],
               max_slip_mm=1e3 * max_slip, slip_mm_per_finger=(1e3 * res["max_slip"]).tolist(),
               max_force_ratio=max_ratio, force_ratio_per_finger=res["max_force_ratio"].tolist(),
               lost_force_fingers=[int(i) for i in np.where(res["lost"])[0]],
               table_load_min=float(res["table_load_min"]), table_load_max=float(res["table_load_max"]),
               max_penetration_pct=100 * res["max_pen"] / S, first_fail=res["first_fail"],
               finger_impulse=res["finger_impulse"].tolist(), diverged=nan,
               per_step={int(k): v for k, v in sorted(per_step.items())}, nsteps=len(plan.steps),
               primitives=[s["primitive"] for s in plan.steps])
    if rec is not None:
        out["record"] = rec
    return out


def _table_diag(plan, st, po, Ro, Rplan, pplan, vload, Mg, data, model, obj_v):
    """What the table contacts do at a failure: planned support vertices unloaded, lifted or
    sliding away from their planned place, unplanned vertices touching."""
    sup = plan.steps[st]["support"]["vertices"]
    X = plan.verts @ Ro.T + po
    Xp = plan.verts @ Rplan.T + pplan
    S = plan.size
    msg = []
    unl = [v for v in sup if vload[v] < 1e-3 * Mg]
    if unl:
        msg.append("support v" + ",".join(map(str, unl)) + " unloaded")
    lifted = [v for v in sup if X[v, 2] > 2e-3 * S]
    if lifted:
        msg.append("v" + ",".join(map(str, lifted)) + " lifted")
    slid = [v for v in sup if np.linalg.norm(X[v, :2] - Xp[v, :2]) > 0.01 * S]
    if slid:
        msg.append("v" + ",".join(map(str, slid)) + " off planned place (slid)")
    extra = [v for v in range(len(plan.verts))
             if v not in sup and Xp[v, 2] > 1e-3 * S and vload[v] > 1e-2 * Mg]
    if extra:
        msg.append("unplanned table contact v" + ",".join(map(str, extra)))
    return "; ".join(msg)


def most_loaded_finger(nominal, plan):
    imp = np.array(nominal["finger_impulse"])
    if imp.max() <= 0:
        # fall back to the commanded forces
        f = np.zeros(plan.nf)
        for s in plan.steps:
            for i, c in enumerate(s["commanded_normal_forces"]):
                f[i] += c or 0.0
        return int(np.argmax(f))
    return int(np.argmax(imp))


def run_control(path, control, nominal=None, **kw):
    plan = Plan(path)
    if control == "drop_finger":
        if nominal is None:
            nominal = replay(plan, **kw)
        i = most_loaded_finger(nominal, plan)
        r = replay(plan, control="drop_finger", drop=i, **kw)
        r["dropped"] = i
        return r
    return replay(plan, control=control, **kw)


# ----------------------------------------------------------------------------------------------
# CLI


def feasible_plans(folder):
    out = []
    for p in sorted(glob.glob(os.path.join(folder, "*.plan.json"))):
        with open(p) as f:
            if json.load(f).get("status") == "found":
                out.append(p)
    return out


HEADER = (f"{'plan':38s} {'ctrl':13s} {'follows':7s} {'pos%':>6s} {'ang°':>6s} {'slip_mm':>8s} "
          f"{'Fratio':>6s} {'lost':>5s} {'tbl_min':>7s} {'fail@':>5s}  mechanism")


def row(r):
    ff = r.get("first_fail")
    fstep = "-" if ff is None else str(ff["step"])
    mech = "" if ff is None else f"{ff['primitive']}/{ff['phase']}: " + ", ".join(ff["why"]) + (
        f" [{ff['table']}]" if ff.get("table") else "")
    lost = ",".join(map(str, r["lost_force_fingers"])) or "-"
    ctrl = r["control"] or "nominal"
    if r.get("dropped") is not None:
        ctrl += f"({r['dropped']})"
    return (f"{r['name']:38s} {ctrl:13s} {'yes' if r['follows'] else 'NO':7s} {r['max_pos_err_pct']:6.2f} "
            f"{r['max_angle_deg']:6.2f} {r['max_slip_mm']:8.2f} {r['max_force_ratio']:6.2f} {lost:>5s} "
            f"{r['table_load_min']:7.2f} {fstep:>5s}  {mech}")


def replay_plan(path, controls=(None,), dt=2.5e-4, slowdown=1.0):
    """Replay one plan nominally and/or under controls; the nominal run (needed to pick the most
    loaded finger for drop_finger) is made once."""
    out = []
    nominal = None
    for c in controls:
        if c is None:
            nominal = replay(path, dt=dt, slowdown=slowdown)
            out.append(nominal)
        else:
            if c == "drop_finger" and nominal is None:
                nominal = replay(path, dt=dt, slowdown=slowdown)
            out.append(run_control(path, c, nominal=nominal, dt=dt, slowdown=slowdown))
    return out


def _worker(args):
    return replay_plan(*args)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("plans", nargs="*", help="plan files (default: every feasible plan in plans/)")
    ap.add_argument("--json", action="store_true", help="print one JSON object per replay")
    ap.add_argument("--control", choices=CONTROLS + ("all", "nominal+all"), default=None,
                    help="a control (must fail), all three, or the nominal replay plus all three")
    ap.add_argument("--dt", type=float, default=2.5e-4, help="physics time step (s)")
    ap.add_argument("--slow", type=float, default=1.0, help="slow-down factor (2 = half speed)")
    ap.add_argument("--jobs", type=int, default=1, help="plans replayed in parallel")
    ap.add_argument("--out", help="write the results (a JSON list) to this file")
    args = ap.parse_args(argv)
    plans = args.plans or feasible_plans(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "plans"))
    if args.control is None:
        ctrls = (None,)
    elif args.control == "all":
        ctrls = CONTROLS
    elif args.control == "nominal+all":
        ctrls = (None,) + CONTROLS
    else:
        ctrls = (args.control,)
    todo = []
    for p in plans:
        plan = Plan(p)
        if plan.status != "found":
            if not args.json:
                print(f"{plan.name:38s} skipped (status {plan.status})", flush=True)
            continue
        todo.append((p, ctrls, args.dt, args.slow))
    if not args.json:
        print(HEADER, flush=True)
    results = []
    if args.jobs > 1:
        import multiprocessing as mp
        with mp.Pool(args.jobs) as pool:
            it = pool.imap(_worker, todo)
            for rs in it:
                _emit(rs, args, results)
    else:
        for t in todo:
            _emit(_worker(t), args, results)
    if args.out:
        with open(args.out, "w") as f:
            json.dump(results, f, indent=1)
    return results


def _emit(rs, args, results):
    for r in rs:
        results.append(r)
        if args.json:
            print(json.dumps(r), flush=True)
        else:
            print(row(r) + f"  ({r['wall']:.1f}s wall, {r['sim_time']:.1f}s sim)", flush=True)


if __name__ == "__main__":
    main()
