//! Exact communication points, through the C ABI of the packaged FMUs: fmi2DoStep
//! accepts a currentCommunicationPoint only where a master's own time arithmetic can
//! put it (a few ulps of the time plus the rounding of the step, `fmi2_export::time`)
//! and refuses anything else with fmi2Error and a message naming the expected and the
//! given point; tested at t = 0, 1e3 and 1.7e9 s (epoch-based time). Long closed
//! loops whose master accumulates time as `t_k = t0 + k·h` (fmpy) or `t += h` run
//! through, and the FMUs' time ends where the master's does.

use fmi2_export::ffi::Fmi2Status;
use fmi2_host::{Fmu, Instance};
use std::ffi::c_int;

use compliance::support::initialized;

const H: f64 = 1e-3;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const START_TIMES: [f64; 3] = [0.0, 1e3, 1.7e9];

fn fmus() -> [&'static Fmu; 2] {
    let (plant, controller) = fmu_build::packaged_fmus();
    [plant, controller]
}

/// An initialized instance at `start` with the default parameters.
fn start(fmu: &Fmu, start: f64) -> Instance<'_> {
    initialized(fmu, "exact time", start, &[])
}

fn last_successful_time(inst: &Instance<'_>) -> f64 {
    let mut t = f64::NAN;
    let s = unsafe { (inst.f().fmi2GetRealStatus)(inst.component, LAST_SUCCESSFUL_TIME, &mut t) };
    assert_eq!(s, Fmi2Status::Ok);
    t
}

fn next_up(x: f64, ulps: u64) -> f64 {
    assert!(x >= 0.0);
    f64::from_bits(x.to_bits() + ulps)
}

/// `doStep(point, h)` on an instance whose time is `time`, expected to be refused
/// with fmi2Error and a message naming both points.
#[track_caller]
fn assert_refused(inst: &mut Instance<'_>, time: f64, point: f64, h: f64) {
    let id = inst.fmu.info.model_identifier.clone();
    let err = inst.do_step(point, h).expect_err(&format!(
        "{id}: doStep({point}, {h}) at t = {time} must be refused"
    ));
    assert_eq!(err.status, Fmi2Status::Error, "{id}: {err}");
    let log = err.log.join("\n");
    assert!(
        log.contains(&format!("expected {time}")) && log.contains(&format!("given {point}")),
        "{id}: the message names the expected and the given point: {log}"
    );
}

#[test]
fn points_off_by_more_than_rounding_are_refused() {
    for fmu in fmus() {
        for t0 in START_TIMES {
            // At the start time, and after one step (the FMU's own time t0 + h).
            for steps in [0, 1] {
                let fresh = || {
                    let mut inst = start(fmu, t0);
                    if steps == 1 {
                        inst.do_step(t0, H).unwrap();
                    }
                    inst
                };
                let time = if steps == 1 { t0 + H } else { t0 };
                // The cases: half a second ahead at 1.7e9, far ahead with a
                // huge step.
                assert_refused(&mut fresh(), time, time + 0.5, H);
                assert_refused(&mut fresh(), time, time + 5.0, 1e10);
                // A step behind, 10 µs behind (42 ulps at 1.7e9).
                assert_refused(&mut fresh(), time, time - H, H);
                assert_refused(&mut fresh(), time, time - 1e-5, H);
                // Half the relative tolerance of 1e-9 the FMUs used to grant: 5e-10 s at
                // 0, 0.5 ns at 1e3, 0.85 s at 1.7e9; no master's rounding comes near.
                let half_old = 0.5e-9 * time.abs().max(1.0);
                assert_refused(&mut fresh(), time, time + half_old, H);
                assert_refused(&mut fresh(), time, time - half_old, H);
                if time > 0.0 {
                    assert_refused(&mut fresh(), time, next_up(time, 1000), H);
                }
            }
        }
    }
}

#[test]
fn points_within_rounding_are_accepted_and_adopted() {
    for fmu in fmus() {
        let id = &fmu.info.model_identifier;
        for t0 in [1e3, 1.7e9] {
            // The FMU's time after one step, and a master's point two ulps beyond it.
            let mut inst = start(fmu, t0);
            inst.do_step(t0, H).unwrap();
            let time = last_successful_time(&inst);
            assert_eq!(time, t0 + H);
            let point = next_up(time, 2);
            inst.do_step(point, H)
                .unwrap_or_else(|e| panic!("{id} at {t0}: 2 ulps off: {e}"));
            // The FMU adopted the master's point: its time is point + h exactly.
            assert_eq!(last_successful_time(&inst), point + H, "{id} at {t0}");
            // And the same two ulps below.
            let time = point + H;
            let below = f64::from_bits(time.to_bits() - 2);
            inst.do_step(below, H)
                .unwrap_or_else(|e| panic!("{id} at {t0}: 2 ulps below: {e}"));
            assert_eq!(last_successful_time(&inst), below + H, "{id} at {t0}");
        }
        // At t = 0 the first point is the start time itself (no rounding has happened).
        let mut inst = start(fmu, 0.0);
        inst.do_step(0.0, H).unwrap();
        assert_eq!(last_successful_time(&inst), H);
    }
}

/// How a master computes its k-th communication point.
#[derive(Clone, Copy, Debug)]
enum Clock {
    /// `t_k = t0 + k·h` (fmpy, and masters with an integer step counter).
    Multiply,
    /// `t += h` after every step.
    Accumulate,
}

/// The closed loop (the interface page's order) for `steps` steps from `t0`, with the
/// master's time from `clock`; returns the master's final time, the FMUs' final
/// times and the largest tracking error of the last second.
fn closed_loop(t0: f64, steps: u64, clock: Clock) -> (f64, [f64; 2], f64) {
    let (plant, ctrl) = fmu_build::packaged_fmus();
    let mut p = start(plant, t0);
    let mut c = start(ctrl, t0);
    let vr3 = |f: &Fmu, n: &str| f.info.vr3(n).unwrap();
    let (p_q, p_qd, p_tau) = (vr3(plant, "q"), vr3(plant, "qd"), vr3(plant, "tau"));
    let (c_q, c_qd, c_tau) = (vr3(ctrl, "q"), vr3(ctrl, "qd"), vr3(ctrl, "tau"));
    let c_err = vr3(ctrl, "error");
    let (mut q, mut qd, mut tau, mut err) = ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 3]);
    let mut t = t0;
    let mut worst_last_second = 0.0f64;
    for k in 0..steps {
        p.get_real(&p_q, &mut q).unwrap();
        p.get_real(&p_qd, &mut qd).unwrap();
        c.set_real(&c_q, &q).unwrap();
        c.set_real(&c_qd, &qd).unwrap();
        c.get_real(&c_tau, &mut tau).unwrap();
        if k + 1000 >= steps {
            c.get_real(&c_err, &mut err).unwrap();
            worst_last_second = err.iter().fold(worst_last_second, |m, e| m.max(e.abs()));
        }
        p.set_real(&p_tau, &tau).unwrap();
        c.do_step(t, H)
            .unwrap_or_else(|e| panic!("{clock:?} from {t0}, step {k} at {t}: {e}"));
        p.do_step(t, H)
            .unwrap_or_else(|e| panic!("{clock:?} from {t0}, step {k} at {t}: {e}"));
        t = match clock {
            Clock::Multiply => t0 + (k + 1) as f64 * H,
            Clock::Accumulate => t + H,
        };
    }
    let times = [last_successful_time(&p), last_successful_time(&c)];
    (t, times, worst_last_second)
}

#[test]
fn a_million_steps_from_0_and_from_1_7e9_with_either_clock() {
    const STEPS: u64 = 1_000_000;
    for t0 in [0.0, 1.7e9] {
        for clock in [Clock::Multiply, Clock::Accumulate] {
            let (t, [tp, tc], worst) = closed_loop(t0, STEPS, clock);
            // The FMUs' time is the end of the last step from the master's point: within
            // the rounding of one step of the master's own next point.
            let tol = fmi2_export::time::point_tolerance(t, t, t0, H);
            assert!(
                (tp - t).abs() <= tol && (tc - t).abs() <= tol,
                "{clock:?} from {t0}: master at {t}, plant at {tp}, controller at {tc}"
            );
            if let Clock::Accumulate = clock {
                // t += h is exactly the FMU's own arithmetic.
                assert_eq!((tp, tc), (t, t), "{clock:?} from {t0}");
            }
            // The loop still controls the arm after 1000 s (the master's time drifts
            // from t0 + 1e6 h with t += h at 1.7e9, by design of the master).
            assert!(worst < 1e-2, "{clock:?} from {t0}: tracking error {worst}");
            println!(
                "{clock:?} from {t0}: {STEPS} steps to {t} (t0 + 1e6 h = {}), tracking error of the last second {worst:.2e} rad",
                t0 + STEPS as f64 * H
            );
        }
    }
}
