//! A local campaign against the study runner, and on 1 against 2 threads:
//!
//! ```text
//! cargo run --release -p fmu-build && cargo bench -p campaign --bench campaign [-- --scenarios N --reps R]
//! ```
//!
//! Takes N scenarios spread over the example campaign (campaigns/example.toml: 20 s at
//! 1 ms, faults of both kinds on every joint, healthy runs) and runs them
//! (a) with the study runner's machinery, `study::run_cases` (each scenario
//!     through `run_fmus`, its full trace recorded, as `--bin study` does),
//! (b) as a campaign, `campaign::run_local` (the campaign's loop, rows appended to
//!     scenarios.csv, the sorted file and summary.json written at the end),
//! both on 1 thread, then (b) on 2 threads. Repetitions alternate; prints the
//! medians per scenario, the ratio (b)/(a) and the 2-thread efficiency T1 / (2 T2).
//!
//! N is 96 by default: on 2 threads the thread that finishes first waits for the
//! other's last scenario, up to one scenario's time, which alone can take the
//! efficiency down to N / (N + 1) (0.96 at N = 24, 0.99 at 96, 0.998 for the 510 of
//! the example campaign); fewer scenarios measure that tail more than the scaling.

use campaign::run::Fmus;
use campaign::spec::Campaign;
use cosim::closed_loop::Scenario;
use std::time::Instant;
use study::{run_cases, Case, Fault, Purpose};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn arg(name: &str, default: usize) -> usize {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|i| args.get(i + 1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

fn main() {
    let n = arg("--scenarios", 96);
    let reps = arg("--reps", 5);
    let path = fmu_build::workspace_root().join("campaigns/example.toml");
    let full = Campaign::load(&path).expect("the example campaign");
    // Every k-th scenario, renumbered: a campaign of its own over all kinds and joints.
    let stride = (full.scenarios.len() / n).max(1);
    let mut sub = full.clone();
    sub.scenarios = full
        .scenarios
        .iter()
        .step_by(stride)
        .take(n)
        .enumerate()
        .map(|(id, s)| campaign::spec::Scenario { id, ..*s })
        .collect();
    let n = sub.scenarios.len();
    let fmus =
        Fmus::load(&fmu_build::fmu_dir()).expect("run `cargo run --release -p fmu-build` first");
    let cases: Vec<Case> = sub
        .scenarios
        .iter()
        .map(|s| {
            let mut scenario = Scenario::paper();
            scenario.stop_time = sub.duration;
            scenario.step = sub.steps[0];
            scenario.plant = sub.plant_parameters(s);
            scenario.controller = sub.controller_parameters();
            Case {
                id: format!("s{}", s.id),
                label: format!("scenario {}", s.id),
                fault: Fault::None,
                purpose: Purpose::Table(0),
                surface: "NFTSM",
                velocity_source: "SOED",
                encoder: None,
                q0: None,
                scenario,
            }
        })
        .collect();
    let scratch = fmu_build::target_dir().join("campaign-bench");
    let campaign_run = |jobs: usize| {
        let dir = scratch.join(format!("jobs{jobs}"));
        let _ = std::fs::remove_dir_all(&dir);
        let start = Instant::now();
        let r = campaign::run_local(&fmus, &sub, &dir, jobs, false, false).expect("campaign");
        assert!(r.complete);
        start.elapsed().as_secs_f64() / n as f64
    };
    let study_run = || {
        let start = Instant::now();
        let results =
            run_cases(&fmus.plant, &fmus.controller, &cases, 1, false).expect("study runner");
        assert_eq!(results.len(), n);
        start.elapsed().as_secs_f64() / n as f64
    };
    println!(
        "{n} scenarios of {} s at {} s from campaigns/example.toml, {reps} alternating reps",
        sub.duration, sub.steps[0]
    );
    let (mut study, mut one, mut two, mut ratio, mut eff) =
        (vec![], vec![], vec![], vec![], vec![]);
    study_run(); // warm-up
    for rep in 0..reps {
        // (a), (b) on 1 and (b) on 2 threads in the order a-b1-b2, then b2-b1-a: each
        // pair compared is measured next to each other, and drift favours none.
        let (s, c1, c2) = if rep % 2 == 0 {
            let s = study_run();
            let c1 = campaign_run(1);
            (s, c1, campaign_run(2))
        } else {
            let c2 = campaign_run(2);
            let c1 = campaign_run(1);
            (study_run(), c1, c2)
        };
        study.push(s);
        one.push(c1);
        two.push(c2);
        ratio.push(c1 / s);
        eff.push(c1 / (2.0 * c2));
    }
    println!("| what | per scenario (median) | ratio (median of reps) |");
    println!("|---|---|---|");
    println!(
        "| (a) study runner (`run_cases`, full trace), 1 thread | {:.1} ms | 1 |",
        1e3 * median(study)
    );
    println!(
        "| (b) local campaign (`run_local`, rows and summary written), 1 thread | {:.1} ms | **{:.3}** × (a) |",
        1e3 * median(one.clone()),
        median(ratio)
    );
    println!(
        "| (b) on 2 threads | {:.1} ms (wall / scenarios) | efficiency T1 / (2 T2) **{:.3}** |",
        1e3 * median(two),
        median(eff)
    );
    let _ = std::fs::remove_dir_all(&scratch);
}
