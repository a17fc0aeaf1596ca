//! [`KneeKinematics`]: poses and velocities of femur, tibia and patella at one instant.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::KneeBody;

/// Pose and velocity of one rigid body in the world (SI, world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyMotion {
    /// Body frame → world.
    pub pose: Isometry3<f64>,
    /// Velocity of the body frame's origin (m/s, world frame).
    pub linear_velocity_m_s: Vector3<f64>,
    /// Angular velocity (rad/s, world frame).
    pub angular_velocity_rad_s: Vector3<f64>,
}

impl BodyMotion {
    /// A body at `pose`, at rest.
    pub fn at_rest(pose: Isometry3<f64>) -> Self {
        Self {
            pose,
            linear_velocity_m_s: Vector3::zeros(),
            angular_velocity_rad_s: Vector3::zeros(),
        }
    }

    /// Velocity (m/s, world) of the material point now at `world_point` (m, world).
    pub fn point_velocity(&self, world_point: &Point3<f64>) -> Vector3<f64> {
        let r = world_point - Point3::from(self.pose.translation.vector);
        self.linear_velocity_m_s + self.angular_velocity_rad_s.cross(&r)
    }
}

/// The motion of the knee's three bodies at one instant: what a ligament path needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KneeKinematics {
    /// Femur, tibia and patella, in [`KneeBody::index`] order.
    pub bodies: [BodyMotion; 3],
}

impl KneeKinematics {
    /// The three bodies at the given poses (body → world), at rest.
    pub fn at_rest(femur: Isometry3<f64>, tibia: Isometry3<f64>, patella: Isometry3<f64>) -> Self {
        Self {
            bodies: [
                BodyMotion::at_rest(femur),
                BodyMotion::at_rest(tibia),
                BodyMotion::at_rest(patella),
            ],
        }
    }

    /// The motion of `body`.
    pub fn body(&self, body: KneeBody) -> &BodyMotion {
        &self.bodies[body.index()]
    }
}
