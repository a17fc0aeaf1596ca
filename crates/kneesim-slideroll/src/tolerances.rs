//! Named numerical tolerances of the post-processor.

/// Smallest norm of a chord (m) or relative velocity (m/s) taken to have a direction: the
/// contact-path tangent e_C falls back to the next estimate below it.
pub const MIN_TANGENT_NORM: f64 = 1e-12;

/// Smallest norm (dimensionless) of a vector built from unit vectors that is still taken to
/// have a direction: a previous tangent projected on the tangent plane, the sagittal tangent
/// e1 × n on a body's surface, and the mean of the tangents at two samples.
pub const MIN_DIRECTION_NORM: f64 = 1e-9;

/// Smallest norm of the cross product e1 × e3 of the joint coordinate system's body axes (a unit
/// vector product) that defines the floating axis e2; below it the axes are parallel (gimbal
/// lock) and the femur's z axis is used.
pub const MIN_FLOATING_AXIS_NORM: f64 = 1e-12;
