//! What the threshold tests share.

/// The largest of a run's ratios per joint `r` (residual over threshold, or share of
/// the widening used), after checking that none reaches 1: a healthy run under `label`
/// raises no flag.
pub fn largest_below_one(label: &str, r: [f64; 3]) -> f64 {
    for (i, x) in r.iter().enumerate() {
        assert!(*x < 1.0, "{label}: joint {} flagged: {r:?}", i + 1);
    }
    r.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}
