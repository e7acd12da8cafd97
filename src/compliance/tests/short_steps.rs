//! Steps that do not advance time, through the C ABI of the packaged FMUs: a step with
//! `t + h == t` in double precision is refused by both FMUs with fmi2Error and a
//! message; a step shorter than the model can sample (Aftc's finite differences
//! divide by the time since its last sample) is refused likewise; a tiny step a model
//! does take (Puma560 integrates it) leaves every output as it was. No accepted call
//! leaves an instance unusable: after each accepted step every output is readable and
//! the next ordinary step is accepted.

use fmi2_export::ffi::Fmi2Status;
use fmi2_host::{Fmu, Instance, Kind};

use compliance::support::initialized;

const H: f64 = 1e-3;

/// Steps at 0 that advance the time, but barely: (steps before, h) with the
/// smallest subnormal, the smallest normal and a tiny h.
const BARELY_ADVANCING: [(usize, f64); 3] = [(0, 5e-324), (0, f64::MIN_POSITIVE), (0, 1e-300)];

fn start(fmu: &Fmu, t0: f64) -> Instance<'_> {
    initialized(fmu, "short steps", t0, &[])
}

/// `steps` steps of H from 0: the time reached.
fn steps_of_h(inst: &mut Instance<'_>, steps: usize) -> f64 {
    for k in 0..steps {
        inst.do_step(k as f64 * H, H).unwrap();
    }
    steps as f64 * H
}

/// Every Real output, read now.
fn outputs(inst: &mut Instance<'_>) -> Result<Vec<f64>, fmi2_host::CallError> {
    let mut vrs: Vec<u32> = inst
        .fmu
        .info
        .variables
        .values()
        .filter(|v| v.causality == "output" && v.kind == Kind::Real)
        .map(|v| v.value_reference)
        .collect();
    vrs.sort_unstable();
    let mut y = vec![0.0; vrs.len()];
    inst.get_real(&vrs, &mut y)?;
    Ok(y)
}

#[track_caller]
fn assert_refused(inst: &mut Instance<'_>, t: f64, h: f64, says: &str) {
    let id = inst.fmu.info.model_identifier.clone();
    let err = inst
        .do_step(t, h)
        .expect_err(&format!("{id}: doStep({t}, {h:e}) must be refused"));
    assert_eq!(err.status, Fmi2Status::Error, "{id}: {err}");
    let log = err.log.join("\n");
    assert!(
        log.contains(&format!("communicationStepSize {h}")) && log.contains(says),
        "{id}: doStep({t}, {h:e}) logged: {log}"
    );
}

#[test]
fn steps_that_do_not_advance_the_time_are_refused_by_both() {
    let (plant, ctrl) = fmu_build::packaged_fmus();
    for fmu in [plant, ctrl] {
        for t0 in [1e3, 1.7e9] {
            // 1e-14 at 1e3 s and 1e-8 at 1.7e9 s are below half an ulp of the time.
            let h = if t0 > 1e6 { 1e-8 } else { 1e-14 };
            assert_eq!(t0 + h, t0);
            for h in [h, 5e-324, f64::MIN_POSITIVE] {
                let mut inst = start(fmu, t0);
                assert_refused(&mut inst, t0, h, "does not advance the time");
            }
            // After an ordinary step too.
            let mut inst = start(fmu, t0);
            inst.do_step(t0, H).unwrap();
            assert_refused(&mut inst, t0 + H, h, "does not advance the time");
        }
    }
}

#[test]
fn aftc_refuses_steps_shorter_than_it_can_sample() {
    let (_, ctrl) = fmu_build::packaged_fmus();
    // (steps before, h): at 0 even a subnormal step advances the time; at 3 ms a
    // step of 1e-15 s does, by a few ulps.
    let cases = BARELY_ADVANCING
        .into_iter()
        .chain([(0, 1e-12), (3, 1e-12), (3, 1e-15)]);
    for (steps_before, h) in cases {
        let mut inst = start(ctrl, 0.0);
        let t = steps_of_h(&mut inst, steps_before);
        let before = outputs(&mut inst).unwrap();
        assert!(t + h != t);
        assert_refused(&mut inst, t, h, "smallest step");
        // Refused before the model saw it: the last outputs stand.
        assert_eq!(outputs(&mut inst).unwrap(), before, "h = {h:e}");
    }
    // The shortest step it takes is taken, and the instance goes on.
    let mut inst = start(ctrl, 0.0);
    inst.do_step(0.0, 1e-9).unwrap();
    let y = outputs(&mut inst).expect("readable after the shortest step");
    assert!(y.iter().all(|x| x.is_finite()), "{y:?}");
    inst.do_step(1e-9, H).unwrap();
    assert!(outputs(&mut inst).unwrap().iter().all(|x| x.is_finite()));
}

#[test]
fn a_tiny_step_of_the_plant_changes_no_output_and_the_run_goes_on() {
    let (plant, _) = fmu_build::packaged_fmus();
    // (steps before, h): subnormal and tiny steps at 0, one ulp of the time at 3 ms.
    let cases = BARELY_ADVANCING
        .into_iter()
        .chain([(3, fmi2_export::time::ulp(3.0 * H))]);
    for (steps_before, h) in cases {
        let mut inst = start(plant, 0.0);
        // A torque, so that the arm moves.
        let tau = plant.info.vr3("tau").unwrap();
        inst.set_real(&tau, &[5.0, 20.0, -3.0]).unwrap();
        let t = steps_of_h(&mut inst, steps_before);
        let before = outputs(&mut inst).unwrap();
        inst.do_step(t, h)
            .unwrap_or_else(|e| panic!("h = {h:e} at {t}: {e}"));
        let after = outputs(&mut inst).expect("readable after a tiny step");
        for (a, b) in after.iter().zip(&before) {
            // As it was, up to the step's own effect (h times a rate of change).
            assert!(
                (a - b).abs() <= 1e3 * h * (1.0 + b.abs()),
                "h = {h:e}: {before:?} -> {after:?}"
            );
        }
        inst.do_step(t + h, H)
            .unwrap_or_else(|e| panic!("the step after h = {h:e}: {e}"));
        assert!(outputs(&mut inst).unwrap().iter().all(|x| x.is_finite()));
    }
}
