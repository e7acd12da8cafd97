//! The reference trajectory of the simulation study.

use diagnosis::math::Vec3;

/// A reference trajectory sample: `q_ref`, `q̇_ref`, `q̈_ref`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference {
    /// `q_ref`.
    pub q: Vec3,
    /// `q̇_ref`.
    pub qd: Vec3,
    /// `q̈_ref`.
    pub qdd: Vec3,
}

/// The study's reference with angular frequency `ω` (read as `π/5` in the project):
/// `q1 = cos(ωt) − 1`, `q2 = cos(ωt + π/2)`, `q3 = sin(ωt + π/2) − 1`, with exact derivatives.
///
/// Evaluated through the identities `cos(ωt + π/2) = −sin(ωt)`, `sin(ωt + π/2) = cos(ωt)`, so
/// that `q_ref(0) = 0` exactly (the rounded `cos(π/2)` would give 6e-17).
pub fn paper_reference(omega: f64, t: f64) -> Reference {
    let (s, c) = (omega * t).sin_cos();
    let w2 = omega * omega;
    Reference {
        q: Vec3::new(c - 1.0, -s, c - 1.0),
        qd: Vec3::new(-omega * s, -omega * c, -omega * s),
        qdd: Vec3::new(-w2 * c, w2 * s, -w2 * c),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_printed_formulas_and_derivatives() {
        let w = std::f64::consts::PI / 5.0;
        let half_pi = std::f64::consts::FRAC_PI_2;
        for &t in &[0.0, 0.37, 2.5, 7.0, 13.3] {
            let r = paper_reference(w, t);
            let printed = Vec3::new(
                (w * t).cos() - 1.0,
                (w * t + half_pi).cos(),
                (w * t + half_pi).sin() - 1.0,
            );
            // Identity vs rounded π/2: a few ulps.
            assert!((r.q - printed).amax() < 1e-15, "t={t}");
            // Derivatives by central differences; truncation ≈ h²ω³/6 ≈ 4e-10, rounding ≈ 1e-11.
            let h = 1e-4;
            let (a, b) = (paper_reference(w, t + h), paper_reference(w, t - h));
            assert!(((a.q - b.q) / (2.0 * h) - r.qd).amax() < 1e-8);
            assert!(((a.qd - b.qd) / (2.0 * h) - r.qdd).amax() < 1e-8);
        }
        let r0 = paper_reference(w, 0.0);
        assert_eq!(r0.q, Vec3::zeros());
        assert_eq!(r0.qd, Vec3::new(0.0, -w, 0.0));
    }
}
