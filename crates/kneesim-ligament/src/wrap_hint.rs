//! [`WrapHint`] and [`WrapHints`]: where a bundle's path went over an ellipsoid at the last
//! evaluation, to start the next geodesic from.

use nalgebra::Matrix2;

use crate::ellipsoid_path::EllipsoidPath;

/// The path one bundle segment took over an ellipsoid at the previous evaluation, and the
/// Newton iteration's last Jacobian, to start the next geodesic from ([`WrapSurface::wrap_from`](crate::WrapSurface::wrap_from)); empty
/// at first, for cylinders and where the segment did not wrap.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WrapHint(pub(crate) Option<(EllipsoidPath, Option<Matrix2<f64>>)>);

/// Per bundle and path segment, its [`WrapHint`] ([`LigamentSet::evaluate_from`](crate::LigamentSet::evaluate_from));
/// kept by the caller from step to step, empty at first.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct WrapHints(pub(crate) Vec<Vec<WrapHint>>);
