//! The scene turned into the matrices of the paper's LPs, computed once per scene.

use nalgebra::{Matrix6, Vector3, Vector6};

use super::cone::{cone_edges, sliding_edge};
use super::scene::Scene;
use super::wrench::{scaling, wrench};

/// The scaled wrench columns of one finger's friction cone.
#[derive(Debug, Clone)]
pub struct FingerColumns {
    /// `U [c_i; p x c_i]` for each cone edge `c_i` (unit edge vectors).
    pub columns: Vec<Vector6<f64>>,
    /// `n . c_i`, the normal force carried by a unit coefficient on each edge (N per unit).
    pub normal_components: Vec<f64>,
    /// The finger's normal-force limit (N).
    pub max_normal_force: f64,
}

impl FingerColumns {
    /// The columns of a finger at `point` with inward unit `normal` (object frame), friction `mu`,
    /// `s` cone edges and normal-force limit `max_normal_force` (N), scaled by `u`.
    pub fn new(
        u: &Matrix6<f64>,
        point: &Vector3<f64>,
        normal: &Vector3<f64>,
        mu: f64,
        s: usize,
        max_normal_force: f64,
    ) -> FingerColumns {
        let edges = cone_edges(normal, mu, s);
        FingerColumns {
            columns: edges.iter().map(|e| u * wrench(point, e)).collect(),
            normal_components: edges.iter().map(|e| e.dot(normal)).collect(),
            max_normal_force,
        }
    }
}

/// Everything the stability LP (eq. 5) and the internal-force LP (eq. 8) need, in scaled wrench space
/// (`w -> U w`, so that the Euclidean norm is the paper's R-norm).
#[derive(Debug, Clone)]
pub struct Statics {
    /// `U`, with `R = U^T U`.
    pub scaling: Matrix6<f64>,
    /// `U Q_known`.
    pub known: Vector6<f64>,
    /// `U [c; p x c]` for every environment cone edge (a sliding contact has one, a sticking one `s`).
    pub environment_columns: Vec<Vector6<f64>>,
    /// For each environment column, the index of its contact.
    pub environment_contact: Vec<usize>,
    /// Per finger, in scene order.
    pub fingers: Vec<FingerColumns>,
}

impl Statics {
    /// Build the matrices of a validated scene.
    pub fn new(scene: &Scene) -> Statics {
        let u = scaling(scene.mass, &scene.inertia)
            .expect("Scene::new checked that the scaling exists (validate::mass_properties)");
        let s = scene.cone_edges;
        let mut environment_columns = Vec::new();
        let mut environment_contact = Vec::new();
        for (i, e) in scene.environment.iter().enumerate() {
            let c = &e.contact;
            let edges = if e.is_sliding() {
                vec![sliding_edge(&c.normal, c.friction, &e.tangential_velocity)]
            } else {
                cone_edges(&c.normal, c.friction, s)
            };
            for edge in edges {
                environment_columns.push(u * wrench(&c.point, &edge));
                environment_contact.push(i);
            }
        }
        let fingers = scene
            .fingers
            .iter()
            .map(|f| {
                let c = &f.contact;
                FingerColumns::new(&u, &c.point, &c.normal, c.friction, s, f.max_normal_force)
            })
            .collect();
        // A known wrench below the LPs' resolution against the force limits is zero: gravity
        // 1e-300 answers as gravity 0 does, not as a solver failure.
        let known = u * scene.known_wrench();
        let known = if crate::numeric::norm(&known)
            < crate::validate::RESOLUTION * scene.largest_force_limit()
        {
            Vector6::zeros()
        } else {
            known
        };
        Statics {
            scaling: u,
            known,
            environment_columns,
            environment_contact,
            fingers,
        }
    }
}
