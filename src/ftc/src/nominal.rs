//! The nominal-model trait: the robot model the controller knows.

use diagnosis::math::{Mat3, Vec3};

/// The nominal robot model the controller knows: `M(q) q̈ + V(q, q̇) + G(q) = τ`.
///
/// `terms(q, q̇)` returns `(M(q), V(q, q̇) + G(q))`. The controller's nominal dynamics are
/// `f(q, q̇) = −M⁻¹(V + G)`, so that `q̈ = f + M⁻¹τ` for the nominal robot. `M` must be
/// invertible (symmetric positive definite for a real robot).
pub trait NominalModel {
    /// `(M(q), V(q, q̇) + G(q))`.
    fn terms(&self, q: &Vec3, qd: &Vec3) -> (Mat3, Vec3);
}

impl<F: Fn(&Vec3, &Vec3) -> (Mat3, Vec3)> NominalModel for F {
    #[inline]
    fn terms(&self, q: &Vec3, qd: &Vec3) -> (Mat3, Vec3) {
        self(q, qd)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closure_is_a_model() {
        let m = |_q: &Vec3, qd: &Vec3| (Mat3::identity() * 2.0, *qd);
        let (mm, b) = m.terms(&Vec3::zeros(), &Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(mm, Mat3::identity() * 2.0);
        assert_eq!(b, Vec3::new(1.0, 2.0, 3.0));
    }
}
