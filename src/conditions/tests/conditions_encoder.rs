//! The 16-bit encoder condition (`q_resolution` = the plant's `encoder_resolution` =
//! 2π/2^16) through the packaged FMUs: the thresholds the default test compares with
//! there (the fixed `torque_threshold` widened by the quantum's bound, `diagnosis::QuantizedTde`)
//! come from the fault-free runs.

use conditions::{fault_free_from_rest, fault_free_on_reference, threshold_ratio, CONDITIONS};

mod common;
use common::largest_below_one;

/// Fault-free 30 s from rest and on the reference with the encoder: the healthy torque
/// residual stays below its threshold on every joint (no flag) and comes within a
/// factor 2 of it on some joint (measured: 0.575 on joint 3 on the reference, 0.573 from
/// rest; see the output), so that the defaults fail
/// this test when they go stale either way (a bound that grew too wide, or a residual
/// that grew).
#[test]
fn encoder_thresholds_come_from_the_fault_free_runs() {
    let (p, f) = fmu_build::packaged_fmus();
    let c = CONDITIONS
        .iter()
        .find(|c| c.encoder > 0.0)
        .expect("the encoder condition");
    let mut worst = 0.0f64;
    for (label, s) in [
        ("from rest", fault_free_from_rest()),
        ("on the reference", fault_free_on_reference()),
    ] {
        let r = threshold_ratio(c, p, f, &s).expect("runs");
        println!(
            "{} {label}: largest |fault_estimate| / detection_threshold {r:.3?}",
            c.name
        );
        worst = worst.max(largest_below_one(label, r));
    }
    assert!(
        worst >= 0.5,
        "the healthy residual peaks at {worst:.3} of the thresholds, less than 1/2: stale (too wide)"
    );
}
