//! The FMI 3.0 tax: the paper's 30 s closed loop (h = 1 ms, the default AFTC with the
//! super-twisting law, fault paper1) run
//!
//! - (a) by the models' Rust code with no FMI in between (`run_direct_summary`),
//! - (b) through the FMI 2.0 FMUs' C ABI (`run_fmus_summary`), and
//! - (c) through the FMI 3.0 FMUs' C ABI (`run_fmus3_summary`: fmi3GetFloat64 of the
//!   arrays q and qd, fmi3SetFloat64, fmi3GetBoolean, fmi3DoStep),
//!
//! interleaved (a, b, c, a, b, c, ...) in one process, as fmi_tax.rs measures (b)/(a);
//! prints the medians of (b)/(a) and (c)/(a) over the repetitions (goal <= 1.10) and
//! (c)/(b). All three give the same summary, checked first.
//!
//! `--against DIR` adds (d): the FMI 3.0 loop on the `Puma560.fmu` and `Aftc.fmu` of
//! DIR (a copy of `target/fmu/fmi3` made before a change), in the same interleaved
//! run, so that a change of the layer is measured side by side with what it replaces.
//!
//! ```text
//! cargo bench -p study --bench fmi3_tax [-- --reps N] [--against DIR]
//! bash scripts/bench_callgrind_fmi3.sh     # the same ratios in instructions (valgrind)
//! ```

mod common;

use common::{full_run, machine, median, timed};
use cosim::closed_loop::{run_direct_summary, run_fmus_summary, Scenario};
use cosim::closed_loop3::run_fmus3_summary;
use fmi3_host::Fmu3;
use std::path::{Path, PathBuf};

/// The FMI 3.0 plant and controller packaged in `dir` (default `target/fmu/fmi3`).
fn fmus3(dir: Option<&Path>) -> (Fmu3, Fmu3) {
    let path = |spec: &fmu_build::FmuSpec| match dir {
        Some(d) => d.join(format!("{}.fmu", spec.model_identifier())),
        None => fmu_build::fmi3::fmu3_path(spec),
    };
    let load = |spec| {
        let p = path(spec);
        Fmu3::load(&p).unwrap_or_else(|e| {
            panic!(
                "{}: {e} (run `cargo run --release -p fmu-build` first)",
                p.display()
            )
        })
    };
    (
        load(&fmu_build::fmi3::PUMA560),
        load(&fmu_build::fmi3::AFTC),
    )
}

/// The directory after `name` on the command line.
fn dir_arg(args: &[String], name: &str) -> Option<PathBuf> {
    let i = args.iter().position(|a| a == name)?;
    Some(PathBuf::from(
        args.get(i + 1)
            .unwrap_or_else(|| panic!("{name} needs a directory")),
    ))
}

/// `--instructions direct|fmi2|fmi3 STOP [DIR]`: one lean run of (a), (b) or (c) of
/// STOP seconds on the FMUs packaged already (for fmi3, those of DIR if given), for
/// counting instructions under callgrind (scripts/bench_callgrind_fmi3.sh takes
/// differences of two stop times).
fn instructions(args: &[String]) {
    let i = args
        .iter()
        .position(|a| a == "--instructions")
        .expect("called with --instructions");
    let mode = args.get(i + 1).map(String::as_str).unwrap_or("direct");
    let stop: f64 = args.get(i + 2).and_then(|s| s.parse().ok()).unwrap_or(1.0);
    let mut scenario = Scenario::paper()
        .plant("fault_scenario", "paper1")
        .on_reference();
    scenario.stop_time = stop;
    let packaged = "packaged FMU (run `cargo run --release -p fmu-build` first)";
    let summary = match mode {
        "direct" => run_direct_summary(&scenario).expect("direct loop"),
        "fmi2" => {
            let load = |spec| fmi2_host::Fmu::load(&fmu_build::fmu_path(spec)).expect(packaged);
            let (plant, ctrl) = (load(&fmu_build::PUMA560), load(&fmu_build::AFTC));
            run_fmus_summary(&plant, &ctrl, &scenario).expect("FMI 2.0 loop")
        }
        "fmi3" => {
            let dir = args.get(i + 3).map(PathBuf::from);
            let (plant, ctrl) = fmus3(dir.as_deref());
            run_fmus3_summary(&plant, &ctrl, &scenario).expect("FMI 3.0 loop")
        }
        other => panic!("--instructions {other}: use direct, fmi2 or fmi3"),
    };
    println!(
        "{mode} {stop} s: {} samples, RMSE {:?}",
        summary.samples,
        summary.rmse()
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--instructions") {
        return instructions(&args);
    }
    let full = full_run();
    let reps = common::arg("--reps").unwrap_or(if full { 15 } else { 1 });
    let mut scenario = Scenario::paper()
        .plant("fault_scenario", "paper1")
        .on_reference();
    if !full {
        scenario.stop_time = 1.0;
    }
    let (plant, ctrl) = common::fmus();
    let (plant3, ctrl3) = fmus3(None);
    let against = dir_arg(&args, "--against").map(|d| (fmus3(Some(&d)), d));
    let direct = || run_direct_summary(&scenario).expect("direct loop");
    let fmi2 = || run_fmus_summary(&plant, &ctrl, &scenario).expect("FMI 2.0 loop");
    let fmi3 = || run_fmus3_summary(&plant3, &ctrl3, &scenario).expect("FMI 3.0 loop");
    let before = |(p, c): &(Fmu3, Fmu3)| run_fmus3_summary(p, c, &scenario).expect("(d) loop");
    let (a, b, c) = (direct(), fmi2(), fmi3());
    assert!(a.stopped.is_none(), "{:?}", a.stopped);
    assert_eq!(a, b, "the FMI 2.0 loop differs from the direct loop");
    assert_eq!(a, c, "the FMI 3.0 loop differs from the direct loop");
    if let Some((fmus, dir)) = &against {
        assert_eq!(a, before(fmus), "the loop on {} differs", dir.display());
    }

    let (mut ta, mut tb, mut tc, mut td) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..reps {
        ta.push(timed(direct).1);
        tb.push(timed(fmi2).1);
        tc.push(timed(fmi3).1);
        if let Some((fmus, _)) = &against {
            td.push(timed(|| before(fmus)).1);
        }
    }
    let ratio =
        |x: &[f64], y: &[f64]| -> Vec<f64> { x.iter().zip(y).map(|(x, y)| y / x).collect() };
    let (rb, rc, rcb) = (ratio(&ta, &tb), ratio(&ta, &tc), ratio(&tb, &tc));
    let (rd, rcd) = (ratio(&ta, &td), ratio(&td, &tc));
    let steps = scenario.steps() as f64;
    println!("{}", machine());
    println!(
        "closed loop: {} s at h = {} s ({} steps), AFTC super-twisting defaults, fault paper1; {reps} interleaved repetitions",
        scenario.stop_time,
        scenario.step,
        scenario.steps()
    );
    println!("{:<44} {:>10} {:>10}", "run", "median s", "us/step");
    for (name, t) in [
        ("(a) run_direct_summary (Rust, no FMI)", &ta),
        ("(b) run_fmus_summary (FMI 2.0, C ABI)", &tb),
        ("(c) run_fmus3_summary (FMI 3.0, C ABI)", &tc),
        ("(d) run_fmus3_summary on --against DIR", &td),
    ] {
        if t.is_empty() {
            continue;
        }
        let m = median(t);
        println!("{name:<44} {m:>10.4} {:>10.3}", m / steps * 1e6);
    }
    let verdict = |r: f64| if r <= 1.10 { "met" } else { "NOT met" };
    let mut taxes = vec![("FMI 2.0 tax (b)/(a)", &rb), ("FMI 3.0 tax (c)/(a)", &rc)];
    if let Some((_, dir)) = &against {
        println!("(d): the FMI 3.0 FMUs of {}", dir.display());
        taxes.push(("FMI 3.0 tax of (d), (d)/(a)", &rd));
    }
    for (name, r) in taxes {
        let m = median(r);
        println!(
            "{name}: median {m:.3} (min {:.3}, max {:.3}) over {reps} triples; goal <= 1.10: {}",
            common::min(r),
            common::max(r),
            verdict(m)
        );
    }
    println!(
        "FMI 3.0 / FMI 2.0 (c)/(b): median {:.3} (min {:.3}, max {:.3})",
        median(&rcb),
        common::min(&rcb),
        common::max(&rcb)
    );
    if against.is_some() {
        println!(
            "this build against (d), (c)/(d): median {:.3} (min {:.3}, max {:.3})",
            median(&rcd),
            common::min(&rcd),
            common::max(&rcd)
        );
    }
}
