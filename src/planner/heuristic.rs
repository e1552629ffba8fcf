//! The search's cost-to-go bound: a small linear programme over what the remaining motions must
//! cover, solved once per task in its dual.
//!
//! From a state, any plan must (F) roll through at least the least total tumble angle `F(face)` of
//! the face graph to the goal face, (D) cover the distance `d` beyond the position tolerance and
//! (Y) the yaw error `y` beyond the yaw tolerance. Per unit of raw amount, a tumble (rad) covers at
//! most `rho_t` metres (the largest chord per radian its centre of mass travels about an edge) and
//! `pi / phi_min` radians of yaw (a tumble turns the yaw by at most half a turn); a slide (m) covers
//! a metre; a rotation about the centre of mass (rad) a radian of yaw; a pivot (rad of turn) a
//! radian of yaw and at most `rho_p` metres (the largest distance from the centre of mass to a
//! vertex), and it also tilts by `2 tilt` per `pivot_angle` turned. With the cost weights `w`, the
//! least cost is at least
//!
//! `min w_t x_t + w_s x_s + w_r x_r + w_p' x_p` subject to `x_t >= F`,
//! `rho_t x_t + x_s + rho_p x_p >= d`, `kappa x_t + x_r + x_p >= y`, `x >= 0`,
//!
//! (only the allowed primitives' variables present; `w_p' = w_p (a + 2 tilt) / a`). Its dual,
//! `max F l_1 + d l_2 + y l_3` over a polytope that does not depend on the state, is attained at
//! one of the polytope's few vertices, listed once: the bound of a state is the largest of a few
//! dot products. It is admissible (a lower bound of every plan's motion cost) and consistent: a
//! motion of cost `c` changes `(F, d, y)` by at most what it covers, and every dual point values
//! that coverage at most `c`. When a requirement is positive and no allowed primitive covers it,
//! the bound is infinite (the goal cannot be reached from that state).

use nalgebra::{DMatrix, DVector};

use super::face_graph::FaceGraph;
use super::lattice::{ObjectState, wrap};
use super::task::{Goal, Primitives};
use crate::geometry::ConvexObject;
use crate::states::CostWeights;

/// The per-unit coverage of each primitive, from the hull and the task's pivot settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Coverage {
    /// Largest horizontal distance (m) the centre of mass moves per radian of tumble.
    pub tumble_metres: f64,
    /// Largest yaw change (rad) per radian of tumble: `pi / phi_min`.
    pub tumble_yaw: f64,
    /// Largest horizontal distance (m) per radian of pivot turn.
    pub pivot_metres: f64,
    /// Cost factor of a pivot per radian turned: `(pivot_angle + 2 tilt) / pivot_angle`.
    pub pivot_factor: f64,
}

impl Coverage {
    /// The coverage of `hull` (object frame, centre of mass at the origin) with pivots of `angle`
    /// (rad) in stances tilted by `tilt` (rad).
    pub fn of(hull: &ConvexObject, angle: f64, tilt: f64) -> Coverage {
        let mut tumble_metres: f64 = 0.0;
        let mut phi_min = f64::INFINITY;
        for e in &hull.edges {
            let [a, b] = e.vertices.map(|v| hull.vertices[v]);
            let axis = b - a;
            let rho = a.cross(&axis).norm() / axis.norm().max(1e-300);
            let phi = e.rolling_angle.max(1e-12);
            tumble_metres = tumble_metres.max(2.0 * rho * (phi / 2.0).sin() / phi);
            phi_min = phi_min.min(phi);
        }
        Coverage {
            tumble_metres,
            tumble_yaw: std::f64::consts::PI / phi_min.max(1e-12),
            pivot_metres: hull.vertices.iter().map(|v| v.norm()).fold(0.0, f64::max),
            pivot_factor: (angle + 2.0 * tilt) / angle.max(1e-12),
        }
    }
}

/// The cost-to-go bound of one task.
#[derive(Debug, Clone)]
pub struct Heuristic {
    goal: Goal,
    /// Least total rolling angle (rad) from each face to the goal face.
    to_goal: Vec<f64>,
    /// Vertices of the dual polytope, `(l_F, l_d, l_y)`.
    vertices: Vec<[f64; 3]>,
    /// Requirements no allowed primitive covers (a positive one makes the bound infinite).
    uncovered: [bool; 3],
}

impl Heuristic {
    /// The bound for `goal` with these primitives, weights and coverage; `faces` gives the tumble
    /// routes (the geometric face graph, or one without the tumbles no finger set can do).
    pub fn new(
        goal: Goal,
        faces: &FaceGraph,
        primitives: Primitives,
        weights: CostWeights,
        cov: Coverage,
    ) -> Heuristic {
        // Rows a . l <= w of the allowed primitives.
        let mut rows: Vec<([f64; 3], f64)> = Vec::new();
        if primitives.tumble {
            rows.push(([1.0, cov.tumble_metres, cov.tumble_yaw], weights.tumble));
        }
        if primitives.slide {
            rows.push(([0.0, 1.0, 0.0], weights.slide));
        }
        if primitives.rotate {
            rows.push(([0.0, 0.0, 1.0], weights.rotate));
        }
        if primitives.pivot {
            rows.push((
                [0.0, cov.pivot_metres, 1.0],
                weights.pivot * cov.pivot_factor,
            ));
        }
        let uncovered: [bool; 3] = std::array::from_fn(|i| rows.iter().all(|(a, _)| a[i] <= 1e-12));
        let active: Vec<usize> = (0..3).filter(|&i| !uncovered[i]).collect();
        // Constraints in the active coordinates: the rows, then l_i >= 0 as -l_i <= 0.
        let mut cons: Vec<(Vec<f64>, f64)> = rows
            .iter()
            .map(|(a, w)| (active.iter().map(|&i| a[i]).collect(), *w))
            .collect();
        for k in 0..active.len() {
            let mut a = vec![0.0; active.len()];
            a[k] = -1.0;
            cons.push((a, 0.0));
        }
        let n = active.len();
        let mut vertices: Vec<[f64; 3]> = Vec::new();
        let mut pick: Vec<usize> = (0..n).collect();
        if n > 0 && cons.len() >= n {
            loop {
                let m = DMatrix::from_fn(n, n, |r, c| cons[pick[r]].0[c]);
                let rhs = DVector::from_fn(n, |r, _| cons[pick[r]].1);
                if let Some(l) = m.lu().solve(&rhs) {
                    let feasible = cons.iter().all(|(a, w)| {
                        let s: f64 = a.iter().zip(l.iter()).map(|(x, y)| x * y).sum();
                        s <= w + 1e-9 * w.abs().max(1.0)
                    });
                    if feasible && l.iter().all(|x| x.is_finite()) {
                        let mut v = [0.0; 3];
                        for (k, &i) in active.iter().enumerate() {
                            v[i] = l[k].max(0.0);
                        }
                        if !vertices.contains(&v) {
                            vertices.push(v);
                        }
                    }
                }
                // Next n-subset of the constraints, in lexicographic order.
                let Some(i) = (0..n).rev().find(|&i| pick[i] < cons.len() - n + i) else {
                    break;
                };
                pick[i] += 1;
                for j in i + 1..n {
                    pick[j] = pick[j - 1] + 1;
                }
            }
        }
        let to_goal = if primitives.tumble {
            faces.angles_to(goal.face)
        } else {
            (0..faces.faces())
                .map(|f| if f == goal.face { 0.0 } else { f64::INFINITY })
                .collect()
        };
        Heuristic {
            goal,
            to_goal,
            vertices,
            uncovered,
        }
    }

    /// The least total rolling angle (rad) from `face` to the goal face (infinite: unreachable).
    pub fn face_angle(&self, face: usize) -> f64 {
        self.to_goal[face]
    }

    /// The least total rolling angle from each face to the goal face.
    pub fn face_angles(&self) -> &[f64] {
        &self.to_goal
    }

    /// The requirements of `s`: face-change angle (rad), distance beyond the tolerance (m), yaw
    /// error beyond the tolerance (rad).
    pub fn requirements(&self, s: &ObjectState) -> [f64; 3] {
        let g = &self.goal;
        let d = (s.pos[0] - g.position[0]).hypot(s.pos[1] - g.position[1]);
        let y = g
            .yaw
            .map_or(0.0, |(y, tol)| (wrap(s.yaw - y).abs() - tol).max(0.0));
        [self.to_goal[s.face], (d - g.tolerance).max(0.0), y]
    }

    /// A lower bound of the least motion cost from `s` to the goal (infinite when no allowed
    /// primitive can cover what remains).
    pub fn bound(&self, s: &ObjectState) -> f64 {
        let b = self.requirements(s);
        if b[0].is_infinite() || (0..3).any(|i| self.uncovered[i] && b[i] > 1e-12) {
            return f64::INFINITY;
        }
        self.vertices
            .iter()
            .map(|v| v[0] * b[0] + v[1] * b[1] + v[2] * b[2])
            .fold(0.0, f64::max)
    }
}
