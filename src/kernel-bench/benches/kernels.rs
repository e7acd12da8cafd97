//! The plant's kernels against plain C, side by side in one run:
//!
//! ```text
//! cargo bench -p kernel-bench [-- --reps 201]
//! ```
//!
//! Times `Plant::acceleration` (forward dynamics) and `Plant::step` over one RK4
//! substep (h = max_step = 1 ms) against c/puma560.c (the same equations, the same
//! libm calls, compiled by cc at -O3), each behind a function call, on 64 states
//! along the paper's trajectory after the fault of paper1. Reps alternate C and Rust;
//! prints the median time per call of each and the median of the per-rep ratios
//! Rust / C (at or below 1: Rust as fast as C).

use kernel_bench::{c_acceleration, c_rk4, rust_acceleration, rust_rk4};
use puma560::{State, Vec3};
use std::hint::black_box;
use std::time::Instant;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let reps = args
        .iter()
        .position(|a| a == "--reps")
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(201usize);
    // States on the paper reference (omega = pi/5) after the onset, slightly off it.
    let omega = std::f64::consts::PI / 5.0;
    let states: Vec<(f64, State, Vec3)> = (0..64)
        .map(|k| {
            let t = 12.0 + k as f64 * 0.01;
            let w = omega * t;
            let q = Vec3::new(
                w.cos() - 1.0 + 1e-4,
                (w + std::f64::consts::FRAC_PI_2).cos() - 2e-4,
                (w + std::f64::consts::FRAC_PI_2).sin() - 1.0 + 3e-4,
            );
            let qd = Vec3::new(
                -omega * w.sin(),
                -omega * (w + std::f64::consts::FRAC_PI_2).sin(),
                omega * (w + std::f64::consts::FRAC_PI_2).cos(),
            );
            (t, State::new(q, qd), Vec3::new(12.0, -60.0, 8.0))
        })
        .collect();
    let calls = 2_000usize;
    let time = |f: &dyn Fn(usize) -> f64| {
        let start = Instant::now();
        let mut acc = 0.0;
        for i in 0..calls {
            acc += f(i);
        }
        black_box(acc);
        start.elapsed().as_secs_f64() * 1e9 / calls as f64
    };
    let acc_c = |i: usize| {
        let (t, s, tau) = &states[i % 64];
        c_acceleration(black_box(*t), black_box(s), black_box(tau)).map_or(0.0, |a| a[0])
    };
    let acc_r = |i: usize| {
        let (t, s, tau) = &states[i % 64];
        rust_acceleration(black_box(*t), black_box(s), black_box(tau)).map_or(0.0, |a| a[0])
    };
    let rk4_c = |i: usize| {
        let (t, s, tau) = &states[i % 64];
        c_rk4(black_box(*t), black_box(s), black_box(tau), black_box(1e-3)).map_or(0.0, |s| s.qd[0])
    };
    let rk4_r = |i: usize| {
        let (t, s, tau) = &states[i % 64];
        rust_rk4(black_box(*t), black_box(s), black_box(tau), black_box(1e-3))
            .map_or(0.0, |s| s.qd[0])
    };
    // Warm-up (caches, frequency).
    for _ in 0..3 {
        time(&acc_c);
        time(&acc_r);
        time(&rk4_c);
        time(&rk4_r);
    }
    let (mut ac, mut ar, mut aq) = (Vec::new(), Vec::new(), Vec::new());
    let (mut rc, mut rr, mut rq) = (Vec::new(), Vec::new(), Vec::new());
    // The C and the Rust time of one kernel, in turn; which goes first alternates
    // with the rep, so that drift favours neither.
    let pair = |rep: usize, c_kernel: &dyn Fn(usize) -> f64, r_kernel: &dyn Fn(usize) -> f64| {
        if rep.is_multiple_of(2) {
            let c = time(c_kernel);
            (c, time(r_kernel))
        } else {
            let r = time(r_kernel);
            (time(c_kernel), r)
        }
    };
    for rep in 0..reps {
        let (c, r) = pair(rep, &acc_c, &acc_r);
        ac.push(c);
        ar.push(r);
        aq.push(r / c);
        let (c, r) = pair(rep, &rk4_c, &rk4_r);
        rc.push(c);
        rr.push(r);
        rq.push(r / c);
    }
    let minmax = |v: &[f64]| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(0.0, f64::max);
        (lo, hi)
    };
    println!("kernels, Rust against plain C (c/puma560.c at -O3), {reps} interleaved reps of {calls} calls");
    println!("| kernel | C (median) | Rust (median) | Rust / C (median of the reps' ratios) | Rust / C (fastest reps) |");
    println!("|---|---|---|---|---|");
    for (name, c, r, q) in [
        ("`Plant::acceleration`", &ac, &ar, &aq),
        ("RK4 substep `Plant::step` (h = max_step)", &rc, &rr, &rq),
    ] {
        // The fastest rep of each is the least disturbed by other load on the machine.
        let (c_min, _) = minmax(c);
        let (r_min, _) = minmax(r);
        println!(
            "| {name} | {:.1} ns | {:.1} ns | **{:.3}** | {:.3} ({r_min:.1} / {c_min:.1} ns) |",
            median(c.clone()),
            median(r.clone()),
            median(q.clone()),
            r_min / c_min
        );
    }
}
