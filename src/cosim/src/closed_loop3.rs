//! The closed loop through the FMI 3.0 FMUs' C ABI, call for call the loop of
//! [`crate::closed_loop::run_fmus`] (read q, qd from the plant; set them on the
//! controller; read its outputs; set tau on the plant; step both), with FMI 3.0
//! arrays: one value reference per vector.

use crate::closed_loop::{Recorder, Scenario, Summary, Trace, CONTROLLER_OUTPUTS};
use crate::Error;
use fmi3_host::{Fmu3, Instance3};

pub fn run_fmus3(plant_fmu: &Fmu3, ctrl_fmu: &Fmu3, s: &Scenario) -> Result<Trace, Error> {
    let mut trace = Trace::default();
    fmu3_loop(plant_fmu, ctrl_fmu, s, &mut trace)?;
    Ok(trace)
}

/// [`run_fmus3`] recording only a [`Summary`] (the benchmarks' FMI 3.0 loop).
pub fn run_fmus3_summary(
    plant_fmu: &Fmu3,
    ctrl_fmu: &Fmu3,
    s: &Scenario,
) -> Result<Summary, Error> {
    let mut summary = Summary::default();
    fmu3_loop(plant_fmu, ctrl_fmu, s, &mut summary)?;
    Ok(summary)
}

fn open<'a>(
    fmu: &'a Fmu3,
    name: &str,
    parameters: &[(String, String)],
    stop: f64,
) -> Result<Instance3<'a>, Error> {
    let mut inst = fmu.instantiate(name)?;
    for (n, v) in parameters {
        inst.set_by_name(n, v)?;
    }
    inst.enter_initialization_mode(0.0, Some(stop))?;
    inst.exit_initialization_mode()?;
    Ok(inst)
}

fn fmu3_loop<R: Recorder>(
    plant_fmu: &Fmu3,
    ctrl_fmu: &Fmu3,
    s: &Scenario,
    rec: &mut R,
) -> Result<(), Error> {
    let mut plant = open(plant_fmu, "plant", &s.plant, s.stop_time)?;
    let mut ctrl = open(ctrl_fmu, "controller", &s.controller, s.stop_time)?;
    let (pi, ci) = (&plant_fmu.info, &ctrl_fmu.info);
    let plant_out = [pi.vr("q")?, pi.vr("qd")?];
    let plant_tau = [pi.vr("tau")?];
    let ctrl_in = [ci.vr("q")?, ci.vr("qd")?];
    let mut ctrl_out = [0u32; 5];
    for (o, name) in ctrl_out.iter_mut().zip(CONTROLLER_OUTPUTS) {
        *o = ci.vr(name)?;
    }
    let detected_vr = [ci.vr("fault_detected")?];
    let mut y = [0.0; 6];
    let mut u = [0.0; 15];
    let mut d = [false; 3];
    let n = s.steps();
    let mut t = 0.0;
    for k in 0..n {
        let (h, next) = s.step_from(k, n, t);
        if let Err(err) = plant.get_float64(&plant_out, &mut y) {
            rec.stop(err.to_string());
            break;
        }
        ctrl.set_float64(&ctrl_in, &y)?;
        if let Err(err) = ctrl.get_float64(&ctrl_out, &mut u) {
            rec.stop(err.to_string());
            break;
        }
        ctrl.get_boolean(&detected_vr, &mut d)?;
        plant.set_float64(&plant_tau, &u[..3])?;
        rec.record(t, &y, &u, d);
        if let Err((err, _)) = plant.do_step(t, h) {
            rec.stop(err.to_string());
            break;
        }
        ctrl.do_step(t, h).map_err(|(x, _)| x)?;
        t = next;
    }
    let _ = plant.terminate();
    let _ = ctrl.terminate();
    Ok(())
}
