//! The cost of one control update (`ftc::Controller::update`, the default AFTC of
//! Aftc.fmu with the nominal rigid-body model) under each detection test, side by side in
//! one run: the paper-literal test (`detection = acceleration`, the default before the
//! host conditions), the default (`detection = torque`, on the motion residual), the
//! quantized-angle path (`q_resolution` = 2π/2^16, the angles rounded to it) and
//! `detection = adaptive`. Each controller is in its steady regime on the paper's
//! trajectory; the four are timed interleaved (a batch of updates of each, in turn, per
//! repetition), and the ratios to the paper-literal update are the medians of the
//! repetitions' ratios (the goal: at most 1.5).
//!
//! ```text
//! cargo bench -p study --bench controller_update [-- --reps N]
//! bash scripts/callgrind_update.sh     # the same ratios in instructions (valgrind)
//! ```

mod common;

use common::{full_run, machine, median};
use fmu_models::aftc::{
    DEFAULT_DETECTION_FILTER_TIME, DEFAULT_THRESHOLD, DEFAULT_THRESHOLD_WIDENING,
    DEFAULT_TORQUE_THRESHOLD,
};
use ftc::{ControllerConfig, Detection};
use std::hint::black_box;
use std::time::Instant;

/// The configurations compared, the paper-literal one first (the ratios' reference).
fn configurations() -> [(&'static str, &'static str, ControllerConfig); 4] {
    let default = common::default_config();
    [
        (
            "paper",
            "paper-literal (detection = acceleration)",
            ControllerConfig {
                detection: Detection::Acceleration(DEFAULT_THRESHOLD),
                ..default
            },
        ),
        ("default", "default (torque, motion residual)", default),
        (
            "quantized",
            "quantized (q_resolution = 2π/2^16)",
            ControllerConfig {
                q_resolution: conditions::ENCODER_16_BIT,
                ..default
            },
        ),
        (
            "adaptive",
            "adaptive (detection = adaptive)",
            ControllerConfig {
                detection: Detection::Adaptive {
                    torque: DEFAULT_TORQUE_THRESHOLD,
                    widening: DEFAULT_THRESHOLD_WIDENING,
                    filter_time: DEFAULT_DETECTION_FILTER_TIME,
                },
                ..default
            },
        ),
    ]
}

/// `n` updates of the steady controller, each from the same state (the update is pure).
fn updates(s: &common::Steady, n: usize) {
    for _ in 0..n {
        let _ = black_box(s.controller.update(
            &common::nominal,
            black_box(&s.state),
            black_box(&s.meas),
            black_box(&s.reference),
            black_box(s.dt),
        ));
    }
}

/// `--instructions NAME N`: N updates of configuration NAME after the set-up, for
/// counting instructions under `valgrind --tool=callgrind` (scripts/callgrind_update.sh
/// takes the difference of two N, so that the set-up cancels out).
fn instructions(args: &[String], i: usize) {
    let name = args.get(i + 1).map(String::as_str).unwrap_or("paper");
    let n: usize = args.get(i + 2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let (_, _, config) = configurations()
        .into_iter()
        .find(|c| c.0 == name)
        .unwrap_or_else(|| {
            panic!("--instructions {name}: use paper, default, quantized or adaptive")
        });
    updates(&common::steady(config), n);
    println!("{name}: {n} updates");
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--instructions") {
        return instructions(&args, i);
    }
    let full = full_run();
    let reps = common::arg("--reps").unwrap_or(if full { 101 } else { 1 });
    let batch = if full { 2000 } else { 10 };
    let configs = configurations();
    let steady: Vec<common::Steady> = configs.iter().map(|c| common::steady(c.2)).collect();
    // Every configuration's update succeeds in its steady state.
    for (s, c) in steady.iter().zip(&configs) {
        s.controller
            .update(&common::nominal, &s.state, &s.meas, &s.reference, s.dt)
            .unwrap_or_else(|e| panic!("{}: {e}", c.1));
    }
    let mut ns = vec![Vec::with_capacity(reps); configs.len()];
    for _ in 0..reps {
        for (s, t) in steady.iter().zip(ns.iter_mut()) {
            let start = Instant::now();
            updates(s, batch);
            t.push(start.elapsed().as_secs_f64() * 1e9 / batch as f64);
        }
    }
    println!("{}", machine());
    println!(
        "control update (Controller::update, default AFTC, steady on the paper's trajectory at 1 ms): {reps} interleaved repetitions of {batch} updates each"
    );
    println!(
        "{:<44} {:>10} {:>14} {:>8} {:>8}",
        "configuration", "median ns", "/ paper (med)", "min", "max"
    );
    for (c, t) in configs.iter().zip(&ns) {
        let ratios: Vec<f64> = t.iter().zip(&ns[0]).map(|(x, p)| x / p).collect();
        println!(
            "{:<44} {:>10.1} {:>14.3} {:>8.3} {:>8.3}",
            c.1,
            median(t),
            median(&ratios),
            common::min(&ratios),
            common::max(&ratios)
        );
    }
    println!("goal: each at most 1.5 x the paper-literal update");
}
