//! The object's face graph: the hull's faces joined by the tumbles between them (one directed edge
//! per tumble, a hull edge giving one in each direction), with their rolling angles. The planner
//! uses it for the cheapest face-change cost to the goal face (an admissible heuristic term), for
//! the tumble routes its direct motions aim along, and, with the tumbles that no finger set can do
//! removed, to prove a goal face unreachable before any search.

use petgraph::Direction;
use petgraph::algo::dijkstra;
use petgraph::graph::{DiGraph, NodeIndex};
use petgraph::visit::{Bfs, EdgeRef, Reversed};

use crate::geometry::RigidObject;
use crate::states::{EdgeRef as HullEdge, Motion, Placement, face_rest_yaw};

/// A tumble between two faces: about which hull edge, by what angle, and where it takes the object.
/// A tumble commutes with translations and turns with the yaw, so `metres` and `turn`, measured
/// from resting at yaw 0, hold from every position and yaw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tumble {
    /// The hull edge turned about.
    pub edge: usize,
    /// The rolling angle (rad).
    pub angle: f64,
    /// Horizontal distance (m) the centre of mass moves.
    pub metres: f64,
    /// Change of the yaw (rad, in `(-pi, pi]`; each face's yaw as `face_rest_yaw` reads it).
    pub turn: f64,
}

impl std::fmt::Display for Tumble {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "edge {} ({:.1} deg)", self.edge, self.angle.to_degrees())
    }
}

/// The face graph of a hull: node `i` is face `i`; an edge `a -> b` is the tumble from resting on
/// `a` to resting on `b`.
#[derive(Debug, Clone)]
pub struct FaceGraph {
    graph: DiGraph<usize, Tumble>,
}

impl FaceGraph {
    /// Every geometric tumble of `object`'s hull (each hull edge, both ways), each applied once
    /// from resting at yaw 0 to measure where it takes the object (a tumble that cannot be applied
    /// is left out).
    pub fn of(object: &RigidObject) -> FaceGraph {
        let hull = &object.hull;
        let mut graph = DiGraph::with_capacity(hull.faces.len(), 2 * hull.edges.len());
        for f in 0..hull.faces.len() {
            graph.add_node(f);
        }
        for (i, e) in hull.edges.iter().enumerate() {
            for (a, b) in [(e.faces[0], e.faces[1]), (e.faces[1], e.faces[0])] {
                let from = Placement::resting(object, a, 0.0, [0.0, 0.0]);
                let tumble = Motion::Tumble {
                    edge: HullEdge::Index(i),
                    substeps: 1,
                };
                let Ok(o) = tumble.apply(object, &from) else {
                    continue;
                };
                let t = o.to.pose.translation.vector;
                let weight = Tumble {
                    edge: i,
                    angle: e.rolling_angle,
                    metres: t.x.hypot(t.y),
                    turn: face_rest_yaw(hull, &o.to.pose.rotation, b),
                };
                graph.add_edge(NodeIndex::new(a), NodeIndex::new(b), weight);
            }
        }
        FaceGraph { graph }
    }

    /// Every tumble: (from face, to face, the tumble), in edge order.
    pub fn tumbles(&self) -> impl Iterator<Item = (usize, usize, &Tumble)> {
        self.graph
            .edge_references()
            .map(|e| (e.source().index(), e.target().index(), e.weight()))
    }

    /// The same graph without the tumbles `(from face, hull edge)` for which `keep` is false.
    pub fn filtered(&self, mut keep: impl FnMut(usize, usize) -> bool) -> FaceGraph {
        FaceGraph {
            graph: self.graph.filter_map(
                |_, &f| Some(f),
                |e, t| {
                    let (a, _) = self.graph.edge_endpoints(e)?;
                    keep(a.index(), t.edge).then_some(*t)
                },
            ),
        }
    }

    /// Number of faces.
    pub fn faces(&self) -> usize {
        self.graph.node_count()
    }

    /// The tumbles out of `face`: (face reached, tumble), by edge index.
    pub fn tumbles_out(&self, face: usize) -> impl Iterator<Item = (usize, &Tumble)> {
        self.directed(face, Direction::Outgoing)
    }

    /// The tumbles into `face`: (face left, tumble), by edge index.
    pub fn tumbles_into(&self, face: usize) -> impl Iterator<Item = (usize, &Tumble)> {
        self.directed(face, Direction::Incoming)
    }

    fn directed(&self, face: usize, dir: Direction) -> impl Iterator<Item = (usize, &Tumble)> {
        let mut out: Vec<(usize, &Tumble)> = self
            .graph
            .edges_directed(NodeIndex::new(face), dir)
            .map(|e| {
                let other = if dir == Direction::Outgoing {
                    e.target()
                } else {
                    e.source()
                };
                (other.index(), e.weight())
            })
            .collect();
        out.sort_by_key(|(_, t)| t.edge);
        out.into_iter()
    }

    /// The least total rolling angle (rad) from every face to `goal` (infinite when no tumble route
    /// reaches it), by Dijkstra's algorithm on the reversed graph.
    pub fn angles_to(&self, goal: usize) -> Vec<f64> {
        let scores = dijkstra(Reversed(&self.graph), NodeIndex::new(goal), None, |e| {
            e.weight().angle
        });
        (0..self.faces())
            .map(|f| {
                scores
                    .get(&NodeIndex::new(f))
                    .copied()
                    .unwrap_or(f64::INFINITY)
            })
            .collect()
    }

    /// The faces reachable from `start` by tumbles (`start` included), in increasing order.
    pub fn reachable_from(&self, start: usize) -> Vec<usize> {
        let mut bfs = Bfs::new(&self.graph, NodeIndex::new(start));
        let mut out = Vec::new();
        while let Some(n) = bfs.next(&self.graph) {
            out.push(n.index());
        }
        out.sort_unstable();
        out
    }

    /// The greedy cheapest tumble route from `from` to the goal whose costs are `to_goal` (from
    /// [`FaceGraph::angles_to`]): the hull edges in order, ties to the lowest edge index. Empty
    /// when `from` is the goal or cannot reach it.
    pub fn route(&self, from: usize, to_goal: &[f64]) -> Vec<usize> {
        let mut route = Vec::new();
        let mut at = from;
        while to_goal[at] > 0.0 && to_goal[at].is_finite() && route.len() < self.faces() {
            let Some((b, t)) = self.next_on_route(at, to_goal) else {
                break;
            };
            route.push(t.edge);
            at = b;
        }
        route
    }

    /// The first tumble out of `face` (lowest edge index) on a cheapest route to the goal whose
    /// costs are `to_goal`: (face reached, tumble).
    pub fn next_on_route(&self, face: usize, to_goal: &[f64]) -> Option<(usize, &Tumble)> {
        self.tumbles_out(face)
            .find(|(b, t)| (t.angle + to_goal[*b] - to_goal[face]).abs() <= 1e-9)
    }

    /// The graph in Graphviz DOT (faces as nodes labelled with their index, tumbles as edges
    /// labelled with the hull edge and angle).
    pub fn to_dot(&self) -> String {
        format!(
            "{}",
            petgraph::dot::Dot::with_attr_getters(
                &self.graph,
                &[],
                &|_, _| String::new(),
                &|_, _| String::new()
            )
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{MassProperties, MassSpec, box_mesh};
    use nalgebra::Vector3;

    #[test]
    fn a_box_reaches_the_opposite_face_in_two_quarter_turns() {
        let mesh = box_mesh([1.0, 1.0, 2.0]);
        let mass = MassProperties::of_mesh(&mesh, MassSpec::Mass(1.0)).unwrap();
        let object = RigidObject::new(&mesh, mass).unwrap();
        let hull = &object.hull;
        let g = FaceGraph::of(&object);
        // Rolling onto a side moves the centre of mass from above one edge's side to the other's.
        assert!(
            g.tumbles()
                .all(|(_, _, t)| t.metres > 0.9 && t.metres < 1.6)
        );
        let bottom = hull.face_towards(&Vector3::new(0.0, 0.0, -1.0)).unwrap().0;
        let top = hull.face_towards(&Vector3::new(0.0, 0.0, 1.0)).unwrap().0;
        let to_top = g.angles_to(top);
        assert!((to_top[bottom] - std::f64::consts::PI).abs() < 1e-12);
        assert_eq!(g.route(bottom, &to_top).len(), 2);
        assert_eq!(g.reachable_from(bottom).len(), 6);
        let none = g.filtered(|_, _| false);
        assert_eq!(none.reachable_from(bottom), vec![bottom]);
        assert!(none.angles_to(top)[bottom].is_infinite());
    }
}
