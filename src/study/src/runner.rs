//! The study runner: every case on worker threads through the loaded FMUs, then the
//! evaluation and the claims.

use crate::claims::claims;
use crate::evaluation::{evaluate, is_singularity, CaseResult, Stop, Study};
use crate::options::Options;
use crate::scenarios::{cases, Case};
use crate::settings::controller_settings;
use crate::Error;
use cosim::closed_loop::{run_fmus, Trace};
use fmi2_host::Fmu;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::Instant;

/// Runs `cases` on `jobs` threads through the loaded FMUs, in parallel, each case with
/// its own instances. Progress goes to stderr when `progress`.
pub fn run_cases(
    plant: &Fmu,
    ctrl: &Fmu,
    cases: &[Case],
    jobs: usize,
    progress: bool,
) -> Result<Vec<CaseResult>, Error> {
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<Result<CaseResult, Error>>>> =
        Mutex::new((0..cases.len()).map(|_| None).collect());
    let n = cases.len();
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, n.max(1)) {
            scope.spawn(|| loop {
                let k = next.fetch_add(1, Ordering::Relaxed);
                if k >= n {
                    break;
                }
                let case = &cases[k];
                let start = Instant::now();
                let r = match run_fmus(plant, ctrl, &case.scenario) {
                    Ok(trace) => Ok(trace),
                    // FTSM refuses to initialize where its equivalent control is
                    // singular (e = 0 with de/dt != 0): a finding about the surface,
                    // recorded as a run that stopped at its start, not an error.
                    Err(e) if is_singularity(&e.to_string()) => Ok(Trace {
                        stopped: Some(e.to_string()),
                        ..Trace::default()
                    }),
                    Err(e) => Err(Error::Case {
                        case: case.id.clone(),
                        source: Box::new(e.into()),
                    }),
                }
                .map(|trace| CaseResult {
                    case: case.clone(),
                    trace,
                    elapsed: start.elapsed(),
                });
                let d = done.fetch_add(1, Ordering::Relaxed) + 1;
                if progress {
                    match &r {
                        Ok(res) => {
                            let note = match Stop::of(&res.trace) {
                                Some(stop) => format!(
                                    " (stopped at t = {:.3} s: {})",
                                    stop.at,
                                    if is_singularity(&stop.message) {
                                        "FTSM singularity"
                                    } else {
                                        "discard"
                                    }
                                ),
                                None => String::new(),
                            };
                            eprintln!(
                                "[{d}/{n}] {} done in {:.1} s{note}",
                                case.id,
                                res.elapsed.as_secs_f64()
                            );
                        }
                        Err(e) => eprintln!("[{d}/{n}] {} FAILED: {e}", case.id),
                    }
                }
                slots.lock().expect("no worker panics holding the lock")[k] = Some(r);
            });
        }
    });
    slots
        .into_inner()
        .expect("no worker panicked holding the lock")
        .into_iter()
        .map(|r| r.unwrap_or(Err(Error::NotRun)))
        .collect()
}

/// Builds and packages the FMUs, loads them, runs every case of [`cases`] and
/// evaluates the study.
pub fn run_study(o: &Options) -> Result<Study, Error> {
    fmu_build::build_all()?;
    let load = |spec: &fmu_build::FmuSpec| Fmu::load(&fmu_build::fmu_path(spec));
    let plant = load(&fmu_build::PUMA560)?;
    let ctrl = load(&fmu_build::AFTC)?;
    run_study_with(&plant, &ctrl, o)
}

/// [`run_study`] on FMUs already loaded.
pub fn run_study_with(plant: &Fmu, ctrl: &Fmu, o: &Options) -> Result<Study, Error> {
    let settings = controller_settings(ctrl, &o.common_controller())?;
    let cases = cases(o);
    let jobs = o.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    if o.progress {
        eprintln!(
            "running {} scenarios of {} s at h = 1 ms on {jobs} thread(s) through Puma560.fmu and Aftc.fmu",
            cases.len(),
            o.stop_time()
        );
    }
    let start = Instant::now();
    let results = run_cases(plant, ctrl, &cases, jobs, o.progress)?;
    let run_time = start.elapsed();
    let mut study = evaluate(o.clone(), settings, results, run_time, jobs);
    study.claims = claims(&study);
    Ok(study)
}
