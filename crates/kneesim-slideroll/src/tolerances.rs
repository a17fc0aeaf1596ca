//! Named numerical tolerances of the post-processor.

/// Smallest norm of a chord (m) or relative velocity (m/s) taken to have a direction: the
/// contact-path tangent e_C falls back to the next estimate below it.
pub const MIN_TANGENT_NORM: f64 = 1e-12;

/// Smallest norm of a previous tangent (unit vector, projected on the tangent plane) still
/// used as the fallback direction: below it the projection has lost its direction.
pub const MIN_PROJECTED_TANGENT_NORM: f64 = 1e-9;

/// Smallest norm of the cross product e1 × e3 of the joint coordinate system's body axes (a unit
/// vector product) that defines the floating axis e2; below it the axes are parallel (gimbal
/// lock) and the femur's z axis is used.
pub const MIN_FLOATING_AXIS_NORM: f64 = 1e-12;
