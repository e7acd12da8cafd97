//! One scenario through the packaged FMUs, and many of them on local threads.
//!
//! The loop is the interface page's master order (read q, qd from the plant; set them
//! on the controller; read its tau; set tau on the plant; step both), written here on
//! the public API of `fmi2_host` because a campaign's step may be a repeating
//! pattern of sizes. With one step size it is `cosim::closed_loop::run_fmus` to
//! the bit (a test checks it). It records only what a row of `scenarios.csv` needs.

use crate::output::Row;
use crate::spec::{Campaign, Scenario};
use crate::Error;
use cosim::closed_loop::joint_vectors;
use fmi2_host::Fmu;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc;

/// The two packaged FMUs, loaded.
pub struct Fmus {
    pub plant: Fmu,
    pub controller: Fmu,
}

impl Fmus {
    /// Loads `Puma560.fmu` and `Aftc.fmu` from `dir`.
    pub fn load(dir: &std::path::Path) -> Result<Fmus, Error> {
        Ok(Fmus {
            plant: Fmu::load(&dir.join("Puma560.fmu"))?,
            controller: Fmu::load(&dir.join("Aftc.fmu"))?,
        })
    }
}

/// What a run of one scenario records: per communication point t_k (before the step
/// from t_k) the detection flags and the tracking error.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// t_k of the step (or the read) the FMUs refused, when they did.
    pub diverged: Option<f64>,
    pub diverged_message: Option<String>,
    /// First t_k >= onset with the flag up, per joint (healthy run: first at all).
    pub first_detection: [Option<f64>; 3],
    /// Some flag was up at a t_k before the onset.
    pub flag_before_onset: bool,
    pub samples: usize,
    pub error_squares: [f64; 3],
}

/// Runs one scenario of `campaign`. `Err` only for what is not a finding: a parameter
/// or an initialization the FMUs refuse (the campaign is wrong, not the scenario).
pub fn run_scenario(fmus: &Fmus, campaign: &Campaign, s: &Scenario) -> Result<Outcome, Error> {
    let points = campaign.communication_points();
    run_scenario_on(fmus, campaign, s, &points)
}

/// [`run_scenario`] on communication points computed once per campaign.
pub fn run_scenario_on(
    fmus: &Fmus,
    campaign: &Campaign,
    s: &Scenario,
    points: &[(f64, f64)],
) -> Result<Outcome, Error> {
    let context = |source: cosim::Error| Error::Scenario { id: s.id, source };
    let (mut plant, mut ctrl) = cosim::closed_loop::initialized_pair(
        &fmus.plant,
        &fmus.controller,
        &campaign.plant_parameters(s),
        &campaign.controller_parameters(),
        campaign.duration,
    )
    .map_err(context)?;
    let e = |x: fmi2_host::CallError| context(x.into());
    let pi = &fmus.plant.info;
    let ci = &fmus.controller.info;
    let plant_out: [u32; 6] = joint_vectors(pi, &["q", "qd"]).map_err(context)?;
    let plant_tau = pi.vr3("tau")?;
    let ctrl_in: [u32; 6] = joint_vectors(ci, &["q", "qd"]).map_err(context)?;
    let ctrl_out: [u32; 6] = joint_vectors(ci, &["tau", "error"]).map_err(context)?;
    let detected_vr = ci.vr3("fault_detected")?;
    let onset = s.fault.map(|f| f.time);

    let mut out = Outcome::default();
    let mut y = [0.0; 6];
    let mut u = [0.0; 6];
    let mut d = [false; 3];
    let stop = |out: &mut Outcome, t: f64, message: String| {
        out.diverged = Some(t);
        out.diverged_message = Some(message);
    };
    for &(t, h) in points {
        if let Err(err) = plant.get_real(&plant_out, &mut y) {
            stop(&mut out, t, err.to_string());
            break;
        }
        ctrl.set_real(&ctrl_in, &y).map_err(e)?;
        if let Err(err) = ctrl.get_real(&ctrl_out, &mut u) {
            stop(&mut out, t, err.to_string());
            break;
        }
        ctrl.get_boolean(&detected_vr, &mut d).map_err(e)?;
        plant.set_real(&plant_tau, &u[..3]).map_err(e)?;
        // Record t_k.
        out.samples += 1;
        for i in 0..3 {
            out.error_squares[i] += u[3 + i] * u[3 + i];
        }
        let after = match onset {
            None => true,
            Some(o) => t >= o - 1e-12,
        };
        for (first, up) in out.first_detection.iter_mut().zip(d) {
            if up {
                if after {
                    first.get_or_insert(t);
                } else {
                    out.flag_before_onset = true;
                }
            }
        }
        if let Err(err) = plant.do_step(t, h) {
            stop(&mut out, t, err.to_string());
            break;
        }
        if let Err(err) = ctrl.do_step(t, h) {
            stop(&mut out, t, err.to_string());
            break;
        }
    }
    let _ = plant.terminate();
    let _ = ctrl.terminate();
    Ok(out)
}

/// Set by SIGINT/SIGTERM: workers take no new scenario, what is done is kept.
static INTERRUPTED: AtomicBool = AtomicBool::new(false);

extern "C" fn on_signal(_: libc::c_int) {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Makes Ctrl-C (and SIGTERM) finish the scenarios under way and stop cleanly.
pub fn catch_interrupts() {
    let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
    // SAFETY: the handler only stores to an atomic, which is async-signal-safe.
    unsafe {
        libc::signal(libc::SIGINT, handler);
        libc::signal(libc::SIGTERM, handler);
    }
}

/// Whether an interrupt arrived.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::SeqCst)
}

/// Runs `ids` of `campaign` on `jobs` threads; every finished row goes to `sink` (on
/// the calling thread, in completion order), which is also called with `None` at
/// least every 200 ms (to redraw a progress display). Stops taking new scenarios after
/// an interrupt. Returns the number of rows delivered.
pub fn run_parallel(
    fmus: &Fmus,
    campaign: &Campaign,
    ids: &[usize],
    jobs: usize,
    mut sink: impl FnMut(Option<Row>) -> Result<(), Error>,
) -> Result<usize, Error> {
    let points = campaign.communication_points();
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel::<Result<Row, Error>>();
    let mut delivered = 0;
    let mut first_error = None;
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, ids.len().max(1)) {
            let tx = tx.clone();
            let (next, failed, points) = (&next, &failed, &points);
            scope.spawn(move || loop {
                if interrupted() || failed.load(Ordering::Relaxed) {
                    break;
                }
                let k = next.fetch_add(1, Ordering::Relaxed);
                let Some(&id) = ids.get(k) else { break };
                let s = &campaign.scenarios[id];
                let r = run_scenario_on(fmus, campaign, s, points).map(|o| Row::new(s, &o));
                if r.is_err() {
                    failed.store(true, Ordering::Relaxed);
                }
                if tx.send(r).is_err() {
                    break;
                }
            });
        }
        drop(tx);
        loop {
            match rx.recv_timeout(std::time::Duration::from_millis(200)) {
                Ok(Ok(row)) => {
                    if first_error.is_none() {
                        match sink(Some(row)) {
                            Ok(()) => delivered += 1,
                            Err(e) => {
                                failed.store(true, Ordering::Relaxed);
                                first_error = Some(e);
                            }
                        }
                    }
                }
                Ok(Err(e)) => {
                    first_error.get_or_insert(e);
                }
                Err(mpsc::RecvTimeoutError::Timeout) => {}
                Err(mpsc::RecvTimeoutError::Disconnected) => break,
            }
            if first_error.is_none() {
                if let Err(e) = sink(None) {
                    failed.store(true, Ordering::Relaxed);
                    first_error = Some(e);
                }
            }
        }
    });
    match first_error {
        Some(e) => Err(e),
        None => Ok(delivered),
    }
}
