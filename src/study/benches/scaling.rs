//! Scaling: N copies of the paper's closed loop (30 s at 1 ms, AFTC defaults, fault
//! paper1) through the packaged FMUs with `run_fmus` (the full trace, as the study
//! records it), on 1 and on 2 worker threads pulling scenarios from one queue (as
//! `study::run_cases` does), each scenario with its own instances of the
//! two FMUs loaded once. Repetitions alternate 1 and 2 threads; prints the medians:
//! wall time per scenario and the parallel efficiency T(1) / (2 T(2)).
//!
//! ```text
//! cargo bench -p study --bench scaling [-- --scenarios N --reps R] [--lean]
//! ```
//!
//! `--lean` runs `run_fmus_summary` instead (no trace): the difference shows what the
//! trace's memory traffic costs the parallel runs.

mod common;

use common::{full_run, machine, median, timed};
use cosim::closed_loop::{run_fmus, run_fmus_summary, Scenario};
use fmi2_host::Fmu;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Runs `n` copies of `scenario` on `jobs` threads; returns the wall time and the
/// mean time of one scenario as its thread saw it.
fn run(
    plant: &Fmu,
    ctrl: &Fmu,
    scenario: &Scenario,
    n: usize,
    jobs: usize,
    lean: bool,
) -> (f64, f64) {
    let next = AtomicUsize::new(0);
    let busy = std::sync::Mutex::new(0.0f64);
    let ((), wall) = timed(|| {
        std::thread::scope(|scope| {
            for _ in 0..jobs {
                scope.spawn(|| {
                    let mut mine = 0.0;
                    while next.fetch_add(1, Ordering::Relaxed) < n {
                        let start = Instant::now();
                        let stopped = if lean {
                            run_fmus_summary(plant, ctrl, scenario)
                                .expect("closed loop")
                                .stopped
                        } else {
                            run_fmus(plant, ctrl, scenario)
                                .expect("closed loop")
                                .stopped
                        };
                        assert!(stopped.is_none(), "{stopped:?}");
                        mine += start.elapsed().as_secs_f64();
                    }
                    *busy.lock().expect("no panic holding the lock") += mine;
                });
            }
        })
    });
    let per_scenario = busy.into_inner().expect("no panic holding the lock") / n as f64;
    (wall, per_scenario)
}

fn main() {
    let full = full_run();
    let lean = std::env::args().any(|a| a == "--lean");
    let n = common::arg("--scenarios").unwrap_or(if full { 8 } else { 2 });
    let reps = common::arg("--reps").unwrap_or(if full { 5 } else { 1 });
    let scenario = common::paper1_scenario(full);
    let (plant, ctrl) = common::fmus();
    run(&plant, &ctrl, &scenario, 2, 2, lean); // warm-up
    let (mut w1, mut w2, mut s1, mut s2) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..reps {
        let (w, s) = run(&plant, &ctrl, &scenario, n, 1, lean);
        w1.push(w);
        s1.push(s);
        let (w, s) = run(&plant, &ctrl, &scenario, n, 2, lean);
        w2.push(w);
        s2.push(s);
    }
    let (t1, t2) = (median(&w1), median(&w2));
    println!("{}", machine());
    println!(
        "{n} scenarios of {} s at h = {} s through the FMUs ({}), {reps} repetitions alternating 1 and 2 threads",
        scenario.stop_time,
        scenario.step,
        if lean { "run_fmus_summary, no trace" } else { "run_fmus, with the trace" }
    );
    println!(
        "{:<10} {:>12} {:>20} {:>22} {:>12}",
        "threads", "wall s", "wall s / scenario", "s / scenario (thread)", "efficiency"
    );
    for (jobs, t, s) in [(1, t1, median(&s1)), (2, t2, median(&s2))] {
        println!(
            "{jobs:<10} {t:>12.3} {:>20.4} {s:>22.4} {:>12.2}",
            t / n as f64,
            t1 / (jobs as f64 * t)
        );
    }
    println!(
        "speed-up on 2 threads: {:.2}; parallel efficiency T(1) / (2 T(2)) = {:.2}",
        t1 / t2,
        t1 / (2.0 * t2)
    );
}
