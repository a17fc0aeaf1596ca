//! [`SpatialTransform`]: a joint's child-frame pose in its parent frame as a function of the
//! coordinates (OpenSim's `CustomJoint` `SpatialTransform`, and the fixed mobilities of
//! `WeldJoint` and `PinJoint`).

use std::collections::HashMap;

use nalgebra::{Isometry3, Translation3, Unit, UnitQuaternion, Vector3};

use crate::TransformFunction;

/// One of a `SpatialTransform`'s six axes.
#[derive(Debug, Clone, PartialEq)]
pub struct TransformAxis {
    /// `rotation1` … `rotation3`, `translation1` … `translation3`.
    pub name: String,
    /// The coordinate driving it (`None`: the function of 0).
    pub coordinate: Option<String>,
    /// The axis (unit or not, as written; normalised when used).
    pub axis: Vector3<f64>,
    /// Angle (rad) or displacement (m) as a function of the coordinate.
    pub function: TransformFunction,
}

/// The pose of a joint's child frame C in its parent frame P as a function of the
/// coordinates: `X_PC = (t, R)` with
/// `R = R(a₁, f₁(q)) · R(a₂, f₂(q)) · R(a₃, f₃(q))` — the three rotations in order, each about
/// its axis in the frame the previous ones produced (a body-fixed sequence, as Simbody's
/// function-based mobiliser applies them) — and `t = Σ fᵢ(q) · aᵢ` over the three translation
/// axes, in P.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialTransform {
    /// Rotation axes, in order.
    pub rotations: Vec<TransformAxis>,
    /// Translation axes.
    pub translations: Vec<TransformAxis>,
}

impl SpatialTransform {
    /// A `CustomJoint`'s transform from its `TransformAxis` list (rotations named
    /// `rotation…`, translations `translation…`; in file order, rotations first). An empty
    /// list is a weld.
    pub fn custom(axes: Vec<TransformAxis>) -> Result<Self, String> {
        let (rotations, translations): (Vec<_>, Vec<_>) = axes
            .into_iter()
            .partition(|a| a.name.starts_with("rotation"));
        if let Some(a) = translations
            .iter()
            .find(|a| !a.name.starts_with("translation"))
        {
            return Err(format!(
                "TransformAxis `{}` is neither a rotation nor a translation",
                a.name
            ));
        }
        if let Some(a) = rotations
            .iter()
            .chain(&translations)
            .find(|a| !(a.axis.norm() > 0.0))
        {
            return Err(format!("TransformAxis `{}` has a zero axis", a.name));
        }
        Ok(Self {
            rotations,
            translations,
        })
    }

    /// A `PinJoint`: rotation about the frames' common z axis by the coordinate.
    pub fn pin(coordinate: Option<String>) -> Self {
        Self {
            rotations: vec![TransformAxis {
                name: "rotation1".into(),
                coordinate,
                axis: Vector3::z(),
                function: TransformFunction::Linear {
                    slope: 1.0,
                    intercept: 0.0,
                },
            }],
            translations: Vec::new(),
        }
    }

    fn q(axis: &TransformAxis, values: &HashMap<String, f64>) -> f64 {
        axis.coordinate
            .as_ref()
            .and_then(|c| values.get(c))
            .copied()
            .unwrap_or(0.0)
    }

    /// `X_PC` at the coordinate values (missing coordinates count as 0).
    pub fn pose(&self, values: &HashMap<String, f64>) -> Isometry3<f64> {
        let mut r = UnitQuaternion::identity();
        for a in &self.rotations {
            let angle = a.function.value(Self::q(a, values));
            r *= UnitQuaternion::from_axis_angle(&Unit::new_normalize(a.axis), angle);
        }
        let t: Vector3<f64> = self
            .translations
            .iter()
            .map(|a| a.axis.normalize() * a.function.value(Self::q(a, values)))
            .sum();
        Isometry3::from_parts(Translation3::from(t), r)
    }

    /// The rotation axis driven by `coordinate`, in P, signed so that increasing the
    /// coordinate turns C about it positively (the function's slope at the value); `None` if
    /// no rotation uses it. Axes after the first are taken as rotated by the earlier ones.
    pub fn rotation_axis_of(
        &self,
        coordinate: &str,
        values: &HashMap<String, f64>,
    ) -> Option<Vector3<f64>> {
        let mut r = UnitQuaternion::identity();
        for a in &self.rotations {
            let q = Self::q(a, values);
            if a.coordinate.as_deref() == Some(coordinate) {
                let slope = a.function.slope(q);
                return (slope != 0.0).then(|| r * a.axis.normalize() * slope.signum());
            }
            r *= UnitQuaternion::from_axis_angle(&Unit::new_normalize(a.axis), a.function.value(q));
        }
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(name: &str, coord: &str, axis: Vector3<f64>, slope: f64) -> TransformAxis {
        TransformAxis {
            name: name.into(),
            coordinate: Some(coord.into()),
            axis,
            function: TransformFunction::Linear {
                slope,
                intercept: 0.0,
            },
        }
    }

    #[test]
    fn rotations_are_body_fixed_and_translations_in_the_parent() {
        let st = SpatialTransform::custom(vec![
            axis("rotation1", "a", Vector3::x(), 1.0),
            axis("rotation2", "b", Vector3::y(), 1.0),
            axis("translation1", "t", Vector3::z(), -1.0),
        ])
        .unwrap();
        let h = std::f64::consts::FRAC_PI_2;
        let values = HashMap::from([
            ("a".to_string(), h),
            ("b".to_string(), h),
            ("t".to_string(), 0.1),
        ]);
        let x = st.pose(&values);
        // Rx(90°)·Ry(90°) maps z to x (see placement's body-fixed XYZ test); t = −0.1 z.
        assert!((x.rotation * Vector3::z() - Vector3::x()).norm() < 1e-12);
        assert!((x.translation.vector - Vector3::new(0.0, 0.0, -0.1)).norm() < 1e-12);
        // b's axis after a's rotation by 90° about x: y ↦ z.
        let b = st.rotation_axis_of("b", &values).unwrap();
        assert!((b - Vector3::z()).norm() < 1e-9);
        let flex =
            SpatialTransform::custom(vec![axis("rotation1", "f", Vector3::x(), -1.0)]).unwrap();
        assert!(
            (flex.rotation_axis_of("f", &HashMap::new()).unwrap() + Vector3::x()).norm() < 1e-12
        );
    }
}
