//! Scalar helpers and vector types, for the diagnosis and for the control laws above it
//! (`ftc` uses the same ones).

/// A 3-vector (one entry per joint).
pub type Vec3 = nalgebra::Vector3<f64>;
/// A 3×3 matrix.
pub type Mat3 = nalgebra::Matrix3<f64>;

/// The sign function of the paper: `1` for `x > 0`, `0` for `x = 0` (both signed zeros),
/// `−1` for `x < 0`; `NaN` stays `NaN`.
#[inline]
pub fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else if x == 0.0 {
        0.0
    } else {
        f64::NAN
    }
}

/// `x^[c] = |x|^c sign(x)`, with `sign(0) = 0`, so `sig_pow(0, c) = 0` for every `c`
/// (also `c ≤ 0`, where `|0|^c` alone would be 1 or ∞). `NaN` in gives `NaN` out.
#[inline]
pub fn sig_pow(x: f64, c: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x.abs().powf(c) * sign(x)
    }
}

/// `|x|^c`, defined as 0 at `x = 0` when `c > 0` and as 1 when `c = 0` (the usual `powf`
/// values); used only with `c ≥ 0` here and in `ftc`.
#[inline]
pub fn abs_pow(x: f64, c: f64) -> f64 {
    x.abs().powf(c)
}

/// Elementwise [`sig_pow`].
#[inline]
pub fn sig_pow_v(x: &Vec3, c: f64) -> Vec3 {
    x.map(|xi| sig_pow(xi, c))
}

/// Elementwise [`sign`].
#[inline]
pub fn sign_v(x: &Vec3) -> Vec3 {
    x.map(sign)
}

/// Whether every entry is finite.
#[inline]
pub fn all_finite(x: &Vec3) -> bool {
    x.iter().all(|v| v.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sign_values() {
        assert_eq!(sign(0.0), 0.0);
        assert_eq!(sign(-0.0), 0.0);
        assert_eq!(sign(3.0), 1.0);
        assert_eq!(sign(-1e-300), -1.0);
        assert_eq!(sign(f64::INFINITY), 1.0);
        assert!(sign(f64::NAN).is_nan());
    }

    #[test]
    fn sig_pow_values() {
        for c in [-1.0, 0.0, 0.5, 1.0, 9.0 / 7.0, 2.0] {
            assert_eq!(sig_pow(0.0, c), 0.0, "c = {c}");
            assert_eq!(sig_pow(-0.0, c), 0.0, "c = {c}");
        }
        assert_eq!(sig_pow(-4.0, 0.5), -2.0);
        assert_eq!(sig_pow(4.0, 0.5), 2.0);
        assert_eq!(sig_pow(-3.0, 1.0), -3.0);
        assert!(sig_pow(f64::NAN, 0.5).is_nan());
    }
}
