//! Contacts between the object and the environment or the robot fingers (object frame).

use nalgebra::Vector3;

/// A point contact on the object. Object frame: origin at the centre of mass.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Contact point (m).
    pub point: Vector3<f64>,
    /// Inward unit normal: the direction in which the contact pushes the object.
    pub normal: Vector3<f64>,
    /// Coulomb friction coefficient (dimensionless, >= 0).
    pub friction: f64,
}

/// An object-environment contact and how its material point moves.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentContact {
    /// Geometry and friction.
    pub contact: Contact,
    /// Tangential velocity of the object's material point (m/s, object frame); zero means sticking.
    pub tangential_velocity: Vector3<f64>,
}

impl EnvironmentContact {
    /// True when the contact slides (non-zero tangential velocity); it then has a single cone edge.
    pub fn is_sliding(&self) -> bool {
        self.tangential_velocity.norm() > 0.0
    }
}

/// A robot fingertip in one-point non-sliding contact with the object.
#[derive(Debug, Clone, PartialEq)]
pub struct Finger {
    /// Geometry and friction.
    pub contact: Contact,
    /// Upper limit of the normal force (N, >= 0).
    pub max_normal_force: f64,
}
