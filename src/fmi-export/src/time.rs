//! Which communication points a step accepts.
//!
//! A master passes `currentCommunicationPoint` from its own time arithmetic; the FMU
//! compares it with its time, the end of the last step (`point + step` of that step,
//! computed from the master's point, so that the FMU's time tracks the master's and
//! no error accumulates on our side). Masters accumulate time in two ways:
//! - `t += h`: the next point is `fl(t + h)`, exactly what the FMU computed;
//! - `t_k = t0 + k·h` (fmpy), `k·h + t0`, or an integer clock converted to seconds
//!   (libcosim, Ecos): each point is rounded once or twice on its own, so it differs
//!   from the FMU's `fl(t_(k-1) + h)` by at most about 2.5 units in the last place of
//!   the largest magnitude involved (`|t|`, `|t0|` and the `k·h` term, which is at most
//!   `|t| + |t0|`), plus the rounding of `h` itself when the master's true step is not
//!   a double (1 ms).
//!
//! So a point is accepted within [`ULPS_OF_TIME`] ulps of `max(|time|, |point|,
//! |start time|)` (the worst case above with a margin of about three, for masters that
//! round more than once, e.g. through an integer clock and a scale) plus
//! [`ULPS_OF_STEP`] ulps of the step: at 1.7e9 s that is 1.9 µs (one ulp is 0.24 µs
//! there), at 1e3 s 0.9 ps, at 0 the first point must be the start time itself.
//! Anything else is refused: a point off by more is not the result of rounding but of
//! a master that lost track of time.

/// Units in the last place of the time magnitude a point may differ by.
pub const ULPS_OF_TIME: f64 = 8.0;
/// Units in the last place of the step size a point may differ by in addition.
pub const ULPS_OF_STEP: f64 = 2.0;

/// The distance from `|x|` to the next double away from zero (the spacing of the
/// doubles at `x`); for the largest finite double, the spacing below it.
pub fn ulp(x: f64) -> f64 {
    let a = x.abs();
    if !a.is_finite() {
        return f64::NAN;
    }
    let next = f64::from_bits(a.to_bits() + 1);
    if next.is_finite() {
        next - a
    } else {
        a - f64::from_bits(a.to_bits() - 1)
    }
}

/// How far a communication point may lie from the FMU's time `time` (see the module
/// documentation): `ULPS_OF_TIME · ulp(max(|time|, |point|, |start_time|)) +
/// ULPS_OF_STEP · ulp(step)`.
pub fn point_tolerance(time: f64, point: f64, start_time: f64, step: f64) -> f64 {
    let scale = time.abs().max(point.abs()).max(start_time.abs());
    ULPS_OF_TIME * ulp(scale) + ULPS_OF_STEP * ulp(step)
}

/// Whether a step from `point` to `point + step` ends after `stop` by more than a
/// master's time arithmetic explains. Unlike a communication point, which the FMU
/// compares with its own time (the master's previous point plus h), stopTime is a
/// fixed number: a master that adds h to its time drifts from it by up to half an ulp
/// per step, so its last step may end that far past stopTime (30.00000000001 after
/// 30,000 steps of 1 ms). Allowed: the rounding of one point plus one ulp of stopTime
/// per step of size `step` between the start time and stopTime.
#[inline]
pub fn ends_after(point: f64, step: f64, start_time: f64, stop: f64) -> bool {
    // Every step but the last ends at or before stop: the allowance below is never
    // negative (or NaN, which refuses nothing), so it need not be computed, nor its
    // division.
    if point + step <= stop {
        return false;
    }
    let steps = ((stop - start_time) / step).abs() + 1.0;
    point + step > stop + point_tolerance(stop, point, start_time, step) + steps * ulp(stop)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ulp_is_the_spacing_of_the_doubles() {
        assert_eq!(ulp(1.0), f64::EPSILON);
        assert_eq!(ulp(-1.0), f64::EPSILON);
        assert_eq!(ulp(0.0), 5e-324);
        assert_eq!(ulp(1.7e9), 2f64.powi(30 - 52));
        assert!(ulp(f64::MAX).is_finite() && ulp(f64::MAX) > 0.0);
        assert!(ulp(f64::NAN).is_nan());
    }

    #[test]
    fn tolerances_at_the_tested_times() {
        // At 0 with a 1 ms step only the rounding of the step is allowed.
        assert!(point_tolerance(0.0, 0.0, 0.0, 1e-3) < 1e-18);
        assert!(point_tolerance(1e3, 1e3, 0.0, 1e-3) < 1e-12);
        let t = 1.7e9;
        assert!(point_tolerance(t, t, t, 1e-3) < 2e-6);
        assert!(point_tolerance(t, t, t, 1e-3) >= 8.0 * ulp(t));
    }

    #[test]
    fn a_master_adding_h_ends_within_the_stop_tolerance() {
        for (start, stop) in [
            (0.0f64, 30.0f64),
            (1e3, 1e3 + 30.0),
            (1.7e9, 1.7e9 + 1000.0),
        ] {
            let h = 1e-3;
            let n = ((stop - start) / h).round() as u64;
            let mut t = start;
            for _ in 0..n - 1 {
                t += h;
            }
            assert!(
                !ends_after(t, h, start, stop),
                "from {start}: last step from {t}"
            );
            // Half a step past stopTime is no rounding, except where a million steps of
            // such a master drift by more (a tenth of a second at 1.7e9).
            let drift = n as f64 * ulp(stop) / 2.0;
            let past = (h / 2.0).max(4.0 * drift);
            assert!(ends_after(stop - h + past, h, start, stop), "from {start}");
        }
    }
}
