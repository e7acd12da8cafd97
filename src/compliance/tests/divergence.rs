//! Diverging runs end gracefully: a plant driven with a huge torque, a closed loop
//! with a hostile controller gain, end with fmi2Discard (or fmi2Error) and a logged
//! message, never with NaN or infinite outputs; after a discard the FMU answers what
//! fmpy asks (fmi2GetBooleanStatus(fmi2Terminated) = true,
//! fmi2GetRealStatus(fmi2LastSuccessfulTime) = the time reached) and can still be
//! terminated and freed. A step too large to compute is refused at once.

use fmi2_export::ffi::Fmi2Status;
use fmi2_host::{Fmu, Instance};
use fmu_build::{AFTC, PUMA560};
use std::ffi::c_int;

use compliance::support::{initialized, load, logged};

const H: f64 = 1e-3;
const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;

fn start<'a>(fmu: &'a Fmu, name: &str, params: &[(&str, &str)]) -> Instance<'a> {
    initialized(fmu, name, 0.0, params)
}

fn vr3(fmu: &Fmu, name: &str) -> [u32; 3] {
    fmu.info.vr3(name).unwrap()
}

/// Every Real output of the FMU, read now.
fn read_outputs(inst: &mut Instance<'_>) -> Result<Vec<f64>, fmi2_host::CallError> {
    let vrs: Vec<u32> = (inst.fmu.info.variables.values())
        .filter(|v| v.causality == "output" && v.kind == fmi2_host::Kind::Real)
        .map(|v| v.value_reference)
        .collect();
    let mut y = vec![0.0; vrs.len()];
    inst.get_real(&vrs, &mut y).map(|()| y)
}

/// Every Real output of the FMU, read now: refused (fmi2Discard/fmi2Error, when
/// computing them diverges too) or finite.
#[track_caller]
fn assert_outputs_finite_or_refused(inst: &mut Instance<'_>, what: &str) {
    match read_outputs(inst) {
        Ok(y) => assert!(y.iter().all(|x| x.is_finite()), "{what}: outputs {y:?}"),
        Err(e) => assert!(
            matches!(e.status, Fmi2Status::Discard | Fmi2Status::Error),
            "{what}: {e}"
        ),
    }
}

/// Every Real output of the FMU, read now; all must be finite.
#[track_caller]
fn assert_outputs_finite(inst: &mut Instance<'_>, what: &str) {
    let y = read_outputs(inst).unwrap_or_else(|e| panic!("{what}: reading the outputs: {e}"));
    assert!(y.iter().all(|x| x.is_finite()), "{what}: outputs {y:?}");
}

/// What fmpy asks after fmi2Discard.
fn status_after_discard(inst: &Instance<'_>) -> (bool, f64) {
    let (f, c) = (inst.f(), inst.component);
    let mut terminated: c_int = -1;
    let mut last = f64::NAN;
    unsafe {
        assert_eq!(
            (f.fmi2GetBooleanStatus)(c, TERMINATED, &mut terminated),
            Fmi2Status::Ok
        );
        assert_eq!(
            (f.fmi2GetRealStatus)(c, LAST_SUCCESSFUL_TIME, &mut last),
            Fmi2Status::Ok
        );
    }
    (terminated == 1, last)
}

/// Ends an instance after its run: terminate (allowed after a failed step), free.
fn finish(mut inst: Instance<'_>) {
    inst.terminate().unwrap();
    inst.reset().unwrap();
}

#[test]
fn plant_with_a_huge_torque_discards_mid_run() {
    let fmu = load(&PUMA560);
    let tau = vr3(&fmu, "tau");
    for (k_switch, torque) in [(250usize, 1e300), (10, 1e200), (400, f64::MAX / 4.0)] {
        let mut inst = start(&fmu, "huge torque", &[("fault_scenario", "paper1")]);
        let mut t = 0.0;
        let mut reached = 0.0;
        let mut outcome = None;
        for k in 0..2000 {
            let u = if k < k_switch {
                [5.0, 20.0, -3.0]
            } else {
                [torque; 3]
            };
            inst.set_real(&tau, &u).unwrap();
            t = k as f64 * H;
            match inst.do_step(t, H) {
                Ok(()) => {
                    // The FMU's time: the end of the last successful step.
                    reached = t + H;
                    assert_outputs_finite(&mut inst, "after a successful step");
                }
                Err(e) => {
                    outcome = Some(e);
                    break;
                }
            }
        }
        let e = outcome.expect("the run diverges");
        assert!(
            matches!(e.status, Fmi2Status::Discard | Fmi2Status::Error),
            "{e}"
        );
        assert_eq!(e.status, Fmi2Status::Discard, "{e}");
        assert!(
            logged(&e.log, &["logStatusDiscard", "fmi2DoStep"]),
            "a message says why: {:?}",
            e.log
        );
        let (terminated, last) = status_after_discard(&inst);
        assert!(terminated, "fmi2Terminated after the discard");
        assert_eq!(last, reached, "fmi2LastSuccessfulTime is the time reached");
        assert!(
            (last - t).abs() < 1e-12,
            "that is where the discarded step began"
        );
        // The outputs are those of the last successful step: finite.
        assert_outputs_finite(&mut inst, "after the discard");
        if k_switch == 250 {
            // No step after that (fmi2Error: not allowed after a failed step); reset works.
            let e = inst.do_step(t, H).expect_err("no step after a discard");
            assert_eq!(e.status, Fmi2Status::Error);
            inst.reset().unwrap();
        } else {
            // What fmpy does next: terminate, free.
            finish(inst);
        }
    }
}

/// Runs plant and controller in the interface's master order until a call fails;
/// returns which FMU failed, its error, and the instances.
struct LoopEnd<'a> {
    failed: &'static str,
    error: fmi2_host::CallError,
    time: f64,
    /// The end of the last step both FMUs made.
    reached: f64,
    plant: Instance<'a>,
    controller: Instance<'a>,
}

fn closed_loop<'a>(
    plant_fmu: &'a Fmu,
    ctrl_fmu: &'a Fmu,
    controller_params: &[(&str, &str)],
    steps: usize,
) -> Option<LoopEnd<'a>> {
    let mut plant = start(plant_fmu, "plant", &[("qd0[2]", "-0.6283185307179586")]);
    let mut controller = start(ctrl_fmu, "controller", controller_params);
    let (p_q, p_qd, p_tau) = (
        vr3(plant_fmu, "q"),
        vr3(plant_fmu, "qd"),
        vr3(plant_fmu, "tau"),
    );
    let (c_q, c_qd, c_tau) = (
        vr3(ctrl_fmu, "q"),
        vr3(ctrl_fmu, "qd"),
        vr3(ctrl_fmu, "tau"),
    );
    let (mut q, mut qd, mut tau) = ([0.0f64; 3], [0.0f64; 3], [0.0f64; 3]);
    // The FMUs' time: the end of the last successful step.
    let mut reached = 0.0;
    for k in 0..steps {
        let t = k as f64 * H;
        let fail = |failed, error, plant, controller| {
            Some(LoopEnd {
                failed,
                error,
                time: t,
                reached,
                plant,
                controller,
            })
        };
        if let Err(e) = plant.get_real(&p_q, &mut q) {
            return fail("plant", e, plant, controller);
        }
        if let Err(e) = plant.get_real(&p_qd, &mut qd) {
            return fail("plant", e, plant, controller);
        }
        assert!(
            q.iter().chain(&qd).all(|x| x.is_finite()),
            "t = {t}: plant outputs {q:?} {qd:?}"
        );
        controller.set_real(&c_q, &q).unwrap();
        controller.set_real(&c_qd, &qd).unwrap();
        if let Err(e) = controller.get_real(&c_tau, &mut tau) {
            return fail("controller", e, plant, controller);
        }
        assert!(tau.iter().all(|x| x.is_finite()), "t = {t}: torque {tau:?}");
        plant.set_real(&p_tau, &tau).unwrap();
        if let Err(e) = controller.do_step(t, H) {
            return fail("controller", e, plant, controller);
        }
        if let Err(e) = plant.do_step(t, H) {
            return fail("plant", e, plant, controller);
        }
        reached = t + H;
    }
    None
}

#[test]
fn hostile_controller_gains_end_the_loop_gracefully() {
    let (plant_fmu, ctrl_fmu) = (load(&PUMA560), load(&AFTC));
    // The sane loop runs to the end.
    assert!(
        closed_loop(&plant_fmu, &ctrl_fmu, &[], 2000).is_none(),
        "the default loop is stable"
    );
    let cases: [&[(&str, &str)]; 4] = [
        &[("K1", "1e12")],
        &[("lambda3", "1e300")],
        &[("lambda1", "1e200"), ("lambda2", "1e200")],
        &[("reaching", "sign"), ("eta", "1e305")],
    ];
    for params in cases {
        let end = closed_loop(&plant_fmu, &ctrl_fmu, params, 20_000)
            .unwrap_or_else(|| panic!("{params:?}: the loop should diverge"));
        let what = format!("{params:?}: {} failed at t = {}", end.failed, end.time);
        assert!(
            matches!(end.error.status, Fmi2Status::Discard | Fmi2Status::Error),
            "{what}: {}",
            end.error
        );
        let category = if end.error.status == Fmi2Status::Discard {
            "logStatusDiscard"
        } else {
            "logStatusError"
        };
        assert!(
            end.error.log.iter().any(|m| m.contains(category)),
            "{what}: a message says why: {:?}",
            end.error.log
        );
        let (mut plant, mut controller) = (end.plant, end.controller);
        let failed = if end.failed == "plant" {
            &plant
        } else {
            &controller
        };
        if end.error.status == Fmi2Status::Discard {
            let (terminated, last) = status_after_discard(failed);
            assert_eq!(last, end.reached, "{what}: fmi2LastSuccessfulTime");
            if end.error.function == "fmi2DoStep" {
                assert!(terminated, "{what}: fmi2Terminated");
            } else {
                // A read that cannot be computed changes nothing (the model's state is
                // intact): not terminated; the step from there fails on its own.
                assert!(!terminated, "{what}: a refused read does not terminate");
                let e = if end.failed == "plant" {
                    &mut plant
                } else {
                    &mut controller
                }
                .do_step(end.time, H)
                .expect_err("the step of what cannot be computed");
                assert_eq!(e.status, Fmi2Status::Discard, "{what}: {e}");
                let failed = if end.failed == "plant" {
                    &plant
                } else {
                    &controller
                };
                assert!(status_after_discard(failed).0, "{what}: fmi2Terminated");
            }
        }
        // The failed FMU answers with the outputs of its last successful step; the
        // other one computes its outputs for the inputs it was given last, which may
        // diverge too, but never gives NaN.
        if end.failed == "plant" {
            assert_outputs_finite(&mut plant, &what);
            assert_outputs_finite_or_refused(&mut controller, &what);
        } else {
            assert_outputs_finite(&mut controller, &what);
            assert_outputs_finite_or_refused(&mut plant, &what);
        }
        println!(
            "{what}: {} ({})",
            end.error.log.last().map_or("", |m| m.as_str()),
            match end.error.status {
                Fmi2Status::Discard => "fmi2Discard",
                _ => "fmi2Error",
            }
        );
        // Terminate what may be terminated (all but an instance in the error state);
        // every instance is freed.
        let errored = end.error.status == Fmi2Status::Error;
        if !(errored && end.failed == "plant") {
            finish(plant);
        }
        if !(errored && end.failed == "controller") {
            finish(controller);
        }
    }
}

#[test]
fn a_step_too_large_to_compute_is_refused_at_once() {
    let fmu = load(&PUMA560);
    for (h, max_step) in [
        (1e300, "0.001"),
        (1e6, "0.001"),
        (1.0, "1e-300"),
        (30.0, "1e-9"),
    ] {
        let mut inst = start(&fmu, "huge step", &[("max_step", max_step)]);
        let started = std::time::Instant::now();
        let e = inst.do_step(0.0, h).expect_err("refused");
        assert!(started.elapsed().as_secs_f64() < 1.0, "refused at once");
        assert_eq!(e.status, Fmi2Status::Error, "{e}");
        assert!(logged(&e.log, &["substeps", "max_step"]), "{:?}", e.log);
    }
    // Just below the limit still steps (10^7 substeps would take seconds: 2 s of
    // 1 ms substeps is the everyday case).
    let mut inst = start(&fmu, "large step", &[]);
    inst.do_step(0.0, 2.0).unwrap();
}

/// Found by the fuzzer (fuzz/corpus/deserialize_state/regression-*): an encoder
/// resolution that is positive but subnormal made q / resolution overflow, and the
/// angle outputs were infinite with fmi2OK. Such an encoder is now ideal.
#[test]
fn a_subnormal_encoder_resolution_gives_finite_angles() {
    let fmu = load(&PUMA560);
    let (q, tau) = (vr3(&fmu, "q"), vr3(&fmu, "tau"));
    let ideal = {
        let mut inst = start(&fmu, "ideal", &[]);
        inst.set_real(&tau, &[5.0, 20.0, -3.0]).unwrap();
        inst.do_step(0.0, 0.1).unwrap();
        let mut y = [0.0; 3];
        inst.get_real(&q, &mut y).unwrap();
        y
    };
    for resolution in ["5e-324", "1e-310", "2.2250738585072014e-308"] {
        let mut inst = start(&fmu, "fine encoder", &[("encoder_resolution", resolution)]);
        inst.set_real(&tau, &[5.0, 20.0, -3.0]).unwrap();
        inst.do_step(0.0, 0.1).unwrap();
        let mut y = [0.0; 3];
        inst.get_real(&q, &mut y).unwrap();
        assert!(y.iter().all(|x| x.is_finite()), "{resolution}: q = {y:?}");
        assert_eq!(y, ideal, "{resolution}: an ideal encoder");
    }
}
