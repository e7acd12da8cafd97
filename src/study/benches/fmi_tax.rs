//! The FMI tax: the paper's 30 s closed loop (h = 1 ms, the default AFTC with the
//! super-twisting law, fault paper1) run
//!
//! - (a) by the models' Rust code with no FMI in between (`run_direct_summary`), and
//! - (b) through the packaged FMUs' C ABI (`run_fmus_summary`: dlopen, fmi2GetReal,
//!   fmi2SetReal, fmi2GetBoolean, fmi2DoStep),
//!
//! interleaved (a, b, a, b, ...) in one process; prints the median of (b)/(a) over
//! the pairs (goal <= 1.10) and the loop's speed as multiples of real time.
//! `--instructions direct|fmi2 STOP` is one lean run for callgrind
//! ([`common::instructions`]). Both
//! record only a summary (final state, RMSE), checked first against the recorded
//! runs `run_direct` / `run_fmus`, whose trace costs are shown too.
//!
//! ```text
//! cargo bench -p study --bench fmi_tax [-- --reps N]
//! bash scripts/bench_callgrind.sh     # the same ratio in instructions (valgrind)
//! ```

mod common;

use common::{machine, median, timed};
use cosim::closed_loop::{run_direct, run_direct_summary, run_fmus, run_fmus_summary, Summary};

fn main() {
    let Some(run) = common::tax_setup() else {
        return;
    };
    let (reps, scenario, plant, ctrl) = (run.reps, run.scenario, run.plant, run.ctrl);
    let direct = || run_direct_summary(&scenario).expect("direct loop");
    let fmus = || run_fmus_summary(&plant, &ctrl, &scenario).expect("FMU loop");

    // The lean runs are the recorded runs without the trace, and the two loops agree.
    let a = direct();
    let b = fmus();
    assert!(a.stopped.is_none(), "{:?}", a.stopped);
    assert_eq!(a, Summary::of(&run_direct(&scenario).expect("direct loop")));
    assert_eq!(
        b,
        Summary::of(&run_fmus(&plant, &ctrl, &scenario).expect("FMU loop"))
    );
    assert_eq!(a, b, "the FMU loop differs from the direct loop");

    let mut ta = Vec::new();
    let mut tb = Vec::new();
    let mut ta_trace = Vec::new();
    let mut tb_trace = Vec::new();
    for _ in 0..reps {
        ta.push(timed(direct).1);
        tb.push(timed(fmus).1);
        ta_trace.push(timed(|| run_direct(&scenario).expect("direct loop")).1);
        tb_trace.push(timed(|| run_fmus(&plant, &ctrl, &scenario).expect("FMU loop")).1);
    }
    let ratios: Vec<f64> = ta.iter().zip(&tb).map(|(a, b)| b / a).collect();
    let steps = scenario.steps() as f64;
    let sim = scenario.stop_time;
    println!("{}", machine());
    println!(
        "closed loop: {sim} s at h = {} s ({} steps), AFTC super-twisting defaults, fault paper1; {reps} interleaved repetitions",
        scenario.step,
        scenario.steps()
    );
    println!(
        "{:<44} {:>10} {:>10} {:>12}",
        "run", "median s", "us/step", "x real time"
    );
    for (name, t) in [
        ("(a) run_direct_summary (Rust, no FMI)", &ta),
        ("(b) run_fmus_summary (FMUs, C ABI)", &tb),
        ("    run_direct (with the trace)", &ta_trace),
        ("    run_fmus (with the trace)", &tb_trace),
    ] {
        let m = median(t);
        println!(
            "{name:<44} {m:>10.4} {:>10.3} {:>12.0}",
            m / steps * 1e6,
            sim / m
        );
    }
    println!(
        "FMI tax (b)/(a): median {:.3} (min {:.3}, max {:.3}) over {reps} pairs; goal <= 1.10: {}",
        median(&ratios),
        common::min(&ratios),
        common::max(&ratios),
        if median(&ratios) <= 1.10 {
            "met"
        } else {
            "NOT met"
        }
    );
    // The physics floor of one step, if `cargo bench --bench floor` has run.
    let dir = fmu_build::target_dir().join("criterion");
    let ns = |id: &str| common::criterion_median_ns(&dir, "floor", id);
    if let (Some(acc), Some(rk4), Some(ctl)) = (
        ns("acceleration"),
        ns("rk4_substep"),
        ns("controller_update"),
    ) {
        let floor = (acc + rk4 + ctl) * 1e-3;
        println!(
            "physics floor of one step (bench floor: acceleration + RK4 substep + control update): {floor:.3} us; (a)/floor {:.2}, (b)/floor {:.2}",
            median(&ta) / steps * 1e6 / floor,
            median(&tb) / steps * 1e6 / floor
        );
    }
    println!(
        "RMSE of the loop (rad): {:?}; final q {:?}",
        a.rmse(),
        a.last_q
    );
}
