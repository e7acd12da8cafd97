//! Sliding surfaces (10b), (11), (12) and their equivalent error accelerations.

use crate::error::ControlError;
use diagnosis::math::{abs_pow, all_finite, sig_pow, sig_pow_v, Vec3};

/// A sliding surface `s(e, ė)`, the same scalar gains on every joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Surface {
    /// Nonsingular terminal sliding mode (10b): `s = e + k ė^[a]`, `k > 0`, `1 < a < 2`.
    Ntsm {
        /// `k` (FMU name `ntsm_k`).
        k: f64,
        /// `a` (FMU name `ntsm_a`).
        a: f64,
    },
    /// Fast terminal sliding mode (11): `s = ė + k1 e^[a1] + k2 e^[a2]`,
    /// `k1, k2 > 0`, `a1 ≥ 1`, `0 < a2 < 1`. Singular when `e → 0` with `ė ≠ 0`.
    Ftsm {
        /// `k1` (FMU name `ftsm_k1`).
        k1: f64,
        /// `a1` (FMU name `ftsm_a1`).
        a1: f64,
        /// `k2` (FMU name `ftsm_k2`).
        k2: f64,
        /// `a2` (FMU name `ftsm_a2`).
        a2: f64,
    },
    /// Nonsingular fast terminal sliding mode (12): `s = e + σ1 e^[φ] + σ2 ė^[l/p]`,
    /// `l, p` odd positive integers, `1 < l/p < 2`, `φ > l/p`, `σ1 ≥ 0`, `σ2 > 0`.
    Nftsm {
        /// `σ1` (FMU name `sigma1`).
        sigma1: f64,
        /// `σ2` (FMU name `sigma2`).
        sigma2: f64,
        /// `φ` (FMU name `phi`).
        phi: f64,
        /// `l` (FMU name `l`), an odd positive integer given as `f64`.
        l: f64,
        /// `p` (FMU name `p`), an odd positive integer given as `f64`.
        p: f64,
    },
}

impl Surface {
    /// The NFTSM surface (12) with the settings of the paper's section V:
    /// `σ1 = 0.8`, `σ2 = 1`, `φ = 1.5`, `l/p = 9/7`.
    pub const SECTION_V: Surface = Surface::Nftsm {
        sigma1: 0.8,
        sigma2: 1.0,
        phi: 1.5,
        l: 9.0,
        p: 7.0,
    };

    /// The sliding variable `s`, elementwise: (10b), (11) or (12).
    pub fn value(&self, e: &Vec3, ed: &Vec3) -> Vec3 {
        match *self {
            Surface::Ntsm { k, a } => e + sig_pow_v(ed, a) * k,
            Surface::Ftsm { k1, a1, k2, a2 } => ed + sig_pow_v(e, a1) * k1 + sig_pow_v(e, a2) * k2,
            Surface::Nftsm {
                sigma1,
                sigma2,
                phi,
                l,
                p,
            } => e + sig_pow_v(e, phi) * sigma1 + sig_pow_v(ed, l / p) * sigma2,
        }
    }

    /// The error acceleration `ë` that makes `ṡ = 0`: the bracket of (17) before `−f + q̈_ref`,
    /// so that the equivalent control is `u_eq = M (ë_eq − f + q̈_ref)` (with `q̈ = f + M⁻¹u`
    /// and `ë = q̈ − q̈_ref`).
    ///
    /// Derivations, as (17) is derived from (13), using `d/dt x^[c] = c |x|^(c−1) ẋ`:
    ///
    /// - **NFTSM** (12): `ṡ = ė + σ1 φ |e|^(φ−1) ė + σ2 (l/p) |ė|^(l/p−1) ë` (13). Setting
    ///   `ṡ = 0` and using `ė / |ė|^(l/p−1) = ė^[2−l/p]`:
    ///   `ë = −(1/σ2)(p/l) (ė^[2−l/p] + σ1 φ |e|^(φ−1) ė^[2−l/p])`, the bracket of (17).
    ///   With `φ > 1` and `0 < 2 − l/p < 1` every power is non-negative: finite everywhere.
    /// - **NTSM** (10b): `ṡ = ė + k a |ė|^(a−1) ë`. Setting `ṡ = 0`:
    ///   `ë = −ė / (k a |ė|^(a−1)) = −(1/(k a)) ė^[2−a]`; with `0 < 2 − a < 1` finite everywhere.
    /// - **FTSM** (11): `ṡ = ë + k1 a1 |e|^(a1−1) ė + k2 a2 |e|^(a2−1) ė`. Setting `ṡ = 0`:
    ///   `ë = −(k1 a1 |e|^(a1−1) + k2 a2 |e|^(a2−1)) ė`. Since `a2 < 1`, `|e|^(a2−1) → ∞` as
    ///   `e → 0`: the surface is singular there unless `ė = 0`. On a joint with `ė = 0` exactly the
    ///   result is taken as 0 (the chain-rule term is `(…)·ė = 0`; this keeps a robot at rest on
    ///   its reference, `e = ė = 0`, regular). When the result is not finite (`e = 0` with
    ///   `ė ≠ 0`, or overflow for tiny `e`) this returns [`ControlError::SurfaceSingular`] for the
    ///   first such joint (0-based index).
    ///
    /// For NTSM and NFTSM a non-finite result can only come from overflow of absurdly large
    /// inputs; it is reported as [`ControlError::NonFinite`].
    pub fn equivalent_error_accel(&self, e: &Vec3, ed: &Vec3) -> Result<Vec3, ControlError> {
        match *self {
            Surface::Ntsm { k, a } => {
                let r = sig_pow_v(ed, 2.0 - a) * (-1.0 / (k * a));
                finite_or(r, "equivalent error acceleration (NTSM)")
            }
            Surface::Nftsm {
                sigma1,
                sigma2,
                phi,
                l,
                p,
            } => {
                let r = l / p;
                let c = -(p / l) / sigma2;
                let out = e.zip_map(ed, |ei, edi| {
                    c * (1.0 + sigma1 * phi * abs_pow(ei, phi - 1.0)) * sig_pow(edi, 2.0 - r)
                });
                finite_or(out, "equivalent error acceleration (NFTSM)")
            }
            Surface::Ftsm { k1, a1, k2, a2 } => {
                let mut out = Vec3::zeros();
                for j in 0..3 {
                    let (ej, edj) = (e[j], ed[j]);
                    if edj == 0.0 {
                        // (…)·ė with ė = 0; also avoids 0·∞ at e = 0.
                        continue;
                    }
                    let v =
                        -(k1 * a1 * abs_pow(ej, a1 - 1.0) + k2 * a2 * abs_pow(ej, a2 - 1.0)) * edj;
                    if !v.is_finite() {
                        return Err(ControlError::SurfaceSingular { joint: j });
                    }
                    out[j] = v;
                }
                Ok(out)
            }
        }
    }
}

fn finite_or(v: Vec3, what: &'static str) -> Result<Vec3, ControlError> {
    if all_finite(&v) {
        Ok(v)
    } else {
        Err(ControlError::NonFinite { what })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surfaces() -> [Surface; 4] {
        [
            Surface::Ntsm { k: 0.7, a: 1.4 },
            Surface::Ftsm {
                k1: 2.0,
                a1: 1.0,
                k2: 1.5,
                a2: 0.6,
            },
            Surface::Ftsm {
                k1: 2.0,
                a1: 1.7,
                k2: 1.5,
                a2: 5.0 / 7.0,
            },
            Surface::SECTION_V,
        ]
    }

    #[test]
    fn zero_at_origin() {
        for s in surfaces() {
            assert_eq!(
                s.value(&Vec3::zeros(), &Vec3::zeros()),
                Vec3::zeros(),
                "{s:?}"
            );
            // At the origin the equivalent acceleration is 0 (FTSM included: ė = 0).
            assert_eq!(
                s.equivalent_error_accel(&Vec3::zeros(), &Vec3::zeros())
                    .unwrap(),
                Vec3::zeros(),
                "{s:?}"
            );
        }
    }

    #[test]
    fn surface_formulas() {
        let e = Vec3::new(0.3, -0.2, 0.0);
        let ed = Vec3::new(-0.5, 0.4, 2.0);
        let s = Surface::SECTION_V.value(&e, &ed);
        let want0 = 0.3 + 0.8 * 0.3f64.powf(1.5) - 0.5f64.powf(9.0 / 7.0);
        // A few ulps of the ~0.5 value.
        assert!((s[0] - want0).abs() < 1e-15);
        assert!((s[2] - 2.0f64.powf(9.0 / 7.0)).abs() < 1e-15);
        let s = Surface::Ntsm { k: 0.7, a: 1.4 }.value(&e, &ed);
        assert!((s[1] - (-0.2 + 0.7 * 0.4f64.powf(1.4))).abs() < 1e-15);
        let s = Surface::Ftsm {
            k1: 2.0,
            a1: 1.0,
            k2: 1.5,
            a2: 0.6,
        }
        .value(&e, &ed);
        assert!((s[1] - (0.4 - 0.4 - 1.5 * 0.2f64.powf(0.6))).abs() < 1e-15);
        assert_eq!(s[2], 2.0);
    }

    /// `ṡ` along a short path with the constant error acceleration `ë`, by central difference:
    /// `e(h) = e + ė h + ë h²/2`, `ė(h) = ė + ë h`.
    fn sdot(s: &Surface, e: &Vec3, ed: &Vec3, edd: &Vec3, h: f64) -> Vec3 {
        let at = |t: f64| s.value(&(e + ed * t + edd * (0.5 * t * t)), &(ed + edd * t));
        (at(h) - at(-h)) / (2.0 * h)
    }

    #[test]
    fn equivalent_accel_makes_sdot_zero() {
        // States away from e = 0 and ė = 0 so that the path stays on one smooth branch.
        let states = [
            (Vec3::new(0.3, -0.2, 0.05), Vec3::new(0.4, 0.1, -0.7)),
            (Vec3::new(-1.2, 0.8, 2.5), Vec3::new(-0.05, 1.5, 0.3)),
        ];
        let h = 1e-5;
        for s in surfaces() {
            for (e, ed) in &states {
                let edd = s.equivalent_error_accel(e, ed).unwrap();
                let d = sdot(&s, e, ed, &edd, h);
                // Central difference: truncation O(h²·s''') ≈ 1e-10·O(10³) at most for these
                // states (|ė| ≥ 0.05 bounds the derivatives of ė^[c]); rounding ≈ 1e-16/h = 1e-11.
                assert!(d.amax() < 1e-6, "{s:?} e={e:?} ed={ed:?}: sdot={d:?}");
                // Sensitivity: another ë gives ṡ clearly nonzero, so the check is not vacuous.
                let d_off = sdot(&s, e, ed, &(edd + Vec3::repeat(0.5)), h);
                assert!(d_off.amin() > 1e-3, "{s:?}: {d_off:?}");
            }
        }
    }

    #[test]
    fn nonsingular_surfaces_are_finite_near_zero() {
        let tiny = [0.0, -0.0, 1e-300, -1e-300, 5e-324, 1e-12];
        for s in [surfaces()[0], surfaces()[3]] {
            for &a in &tiny {
                for &b in &tiny {
                    for (e, ed) in [
                        (Vec3::new(a, b, 0.3), Vec3::new(b, a, -0.2)),
                        (Vec3::new(a, 1.0, b), Vec3::new(0.0, b, a)),
                    ] {
                        let r = s.equivalent_error_accel(&e, &ed).unwrap();
                        assert!(all_finite(&r), "{s:?} {e:?} {ed:?} -> {r:?}");
                        assert!(all_finite(&s.value(&e, &ed)));
                    }
                }
            }
            // ė = 0 gives ë = 0 whatever e is (ė^[2−a] factor).
            let r = s
                .equivalent_error_accel(&Vec3::new(1.0, -2.0, 0.0), &Vec3::zeros())
                .unwrap();
            assert_eq!(r, Vec3::zeros());
        }
    }

    #[test]
    fn ftsm_singular_at_zero_error_with_motion() {
        for s in [surfaces()[1], surfaces()[2]] {
            let r = s.equivalent_error_accel(&Vec3::new(0.1, 0.0, 0.2), &Vec3::new(0.3, 0.5, 0.0));
            assert_eq!(r, Err(ControlError::SurfaceSingular { joint: 1 }), "{s:?}");
            // ė = 0 on the joint with e = 0 is regular.
            let r = s.equivalent_error_accel(&Vec3::new(0.1, 0.0, 0.2), &Vec3::new(0.3, 0.0, 0.1));
            assert!(r.is_ok());
            // Near zero the result is finite but grows like |e|^(a2−1).
            let r1 = s
                .equivalent_error_accel(&Vec3::repeat(1e-6), &Vec3::repeat(1.0))
                .unwrap();
            let r2 = s
                .equivalent_error_accel(&Vec3::repeat(1e-8), &Vec3::repeat(1.0))
                .unwrap();
            assert!(r2[0].abs() > 3.0 * r1[0].abs());
        }
    }
}
