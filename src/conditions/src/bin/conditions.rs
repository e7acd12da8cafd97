//! Runs the condition matrix of the fault diagnosis through the packaged FMUs
//! (target/fmu) and prints it as the README's Markdown table: per condition, the
//! samples with a flag up in the fault-free runs (from rest, on the reference), the
//! detection delay of paper1, of the start-up bias and of the custom faults per
//! joint, and paper1's tracking RMSE; then the healthy residual maxima per condition.
//!
//! ```text
//! cargo run --release -p fmu-build && cargo run --release -p conditions --bin conditions
//! ```
//!
//! `--json` prints, instead of the table, every run's measures for the fmpy test of the
//! matrix (tests/python/test_conditions_fmpy.py): `{"custom_faults": [{label, joint
//! (1-based), kind, value, time}], "conditions": [{name, step, pattern, jacobi, encoder,
//! runs: {LABEL: {samples, flagged_samples, first_detection: [s or null; 3], rmse}}}]}`,
//! the run labels `fault-free from rest`, `fault-free on the reference`, `paper1`,
//! `startup bias` and each custom fault's label; reals in shortest round-trip form.

use conditions::{
    fault_free_from_rest, fault_free_on_reference, flagged_samples, paper1, paper1_onset,
    startup_bias, Condition, Error, Isolation, CONDITIONS, CUSTOM_FAULTS, STARTUP_FAULT_TIME,
};
use cosim::closed_loop::{Scenario, Trace};
use serde_json::{json, Map, Value};
use std::process::ExitCode;

fn ms(iso: &Isolation, window: f64) -> String {
    let mark = if iso.holds(window) { "" } else { " ✗" };
    match iso.delay {
        Some(d) => format!("{:.0}{mark}", d * 1e3),
        None => "never ✗".into(),
    }
}

/// What `--json` keeps of a run.
fn measures(t: &Trace) -> Value {
    json!({
        "samples": t.time.len(),
        "flagged_samples": flagged_samples(t).0,
        "first_detection": t.first_detection(0.0),
        "rmse": t.rmse(0.0),
    })
}

/// The row of `c`; every run's [`measures`] go into `runs` by label.
fn row(
    c: &Condition,
    extra: &[(String, String)],
    runs: &mut Map<String, Value>,
) -> Result<(String, [f64; 3]), Error> {
    let (p, f) = fmu_build::packaged_fmus();
    let run = |mut s: Scenario| {
        s.controller.extend(extra.iter().cloned());
        c.run(p, f, &s)
    };
    let free = |t: &Trace| {
        let (n, frac) = flagged_samples(t);
        format!("{n} ({:.1} %)", 100.0 * frac)
    };
    let rest = run(fault_free_from_rest())?;
    let reference = run(fault_free_on_reference())?;
    let (torque, _) = rest.max_residuals(0.0, f64::INFINITY);
    let (t2, _) = reference.max_residuals(0.0, f64::INFINITY);
    let healthy = std::array::from_fn(|i| torque[i].max(t2[i]));
    let w = c.detection_window();
    let p1 = run(paper1())?;
    let p1_iso = Isolation::of(&p1, 0, paper1_onset());
    let rmse = p1.rmse(0.0);
    let startup_run = run(startup_bias())?;
    let startup = Isolation::of(&startup_run, 0, STARTUP_FAULT_TIME);
    for (label, t) in [
        ("fault-free from rest", &rest),
        ("fault-free on the reference", &reference),
        ("paper1", &p1),
        ("startup bias", &startup_run),
    ] {
        runs.insert(label.into(), measures(t));
    }
    let mut custom = Vec::new();
    for fault in CUSTOM_FAULTS {
        let t = run(fault.scenario())?;
        custom.push(ms(&Isolation::of(&t, fault.joint, fault.time), w));
        runs.insert(fault.label(), measures(&t));
    }
    Ok((
        format!(
            "| {} | {} | {} | {} | {} | {} | {} |",
            c.name,
            free(&rest),
            free(&reference),
            ms(&p1_iso, w),
            ms(&startup, 0.05),
            custom.join(" / "),
            rmse.map(|r| {
                let mark = if r > c.rmse_bound() { " ✗" } else { "" };
                format!("{r:.1e}{mark}")
            })
            .join(", ")
        ),
        healthy,
    ))
}

fn main() -> ExitCode {
    // Extra controller parameters NAME=VALUE for every run (to explore settings).
    let args: Vec<String> = std::env::args().collect();
    let extra: Vec<(String, String)> = args
        .iter()
        .enumerate()
        .skip(1)
        .filter(|(i, _)| args[i - 1] != "--only")
        .filter_map(|(_, a)| {
            a.split_once('=')
                .map(|(n, v)| (n.to_string(), v.to_string()))
        })
        .collect();
    let as_json = args.iter().any(|a| a == "--json");
    if !as_json {
        println!("| condition | fault-free from rest: samples flagged | fault-free on the reference: samples flagged | paper1: delay (ms) | 12 N.m bias at 0.1 s from rest: delay (ms) | custom faults: delay (ms), bias j1 / j2 / j3, gain +100 % j2 / loss 50 % j2 / loss 75 % j3 | paper1: RMSE (rad) |");
        println!("|---|---|---|---|---|---|---|");
    }
    let mut conditions = Vec::new();
    let mut maxima = Vec::new();
    // `--only TEXT`: the conditions whose name contains TEXT.
    let only = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|i| args.get(i + 1).cloned());
    for c in CONDITIONS
        .iter()
        .filter(|c| only.as_ref().is_none_or(|o| c.name.contains(o.as_str())))
    {
        let mut runs = Map::new();
        match row(c, &extra, &mut runs) {
            Ok((line, healthy)) => {
                if !as_json {
                    println!("{line}");
                }
                maxima.push((c.name, healthy));
                conditions.push(json!({
                    "name": c.name, "step": c.step, "pattern": c.pattern,
                    "jacobi": c.jacobi, "encoder": c.encoder, "runs": runs,
                }));
            }
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        }
    }
    if as_json {
        let faults: Vec<Value> = CUSTOM_FAULTS
            .iter()
            .map(|f| {
                json!({"label": f.label(), "joint": f.joint + 1, "kind": f.kind,
                       "value": f.value, "time": f.time})
            })
            .collect();
        println!(
            "{}",
            json!({"custom_faults": faults, "conditions": conditions})
        );
        return ExitCode::SUCCESS;
    }
    println!();
    for (name, m) in maxima {
        println!("healthy |fault_estimate| maxima, {name}: {m:.2?} N.m");
    }
    ExitCode::SUCCESS
}
