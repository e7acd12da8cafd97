//! The closed loop through the FMI 3.0 FMUs' C ABI: the loop of
//! [`crate::closed_loop::run_fmus`] (written once for both versions over
//! [`crate::exchange::LoopInstance`]), with FMI 3.0 arrays: one value reference per vector.

use crate::closed_loop::{gauss_seidel, Recorder, Scenario, Summary, Trace};
use crate::exchange::Exchanged;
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
    let plant = open(plant_fmu, "plant", &s.plant, s.stop_time)?;
    let ctrl = open(ctrl_fmu, "controller", &s.controller, s.stop_time)?;
    let (pi, ci) = (&plant_fmu.info, &ctrl_fmu.info);
    let vr = Exchanged::of(|name| Ok([pi.vr(name)?]), |name| Ok([ci.vr(name)?]))?;
    gauss_seidel(plant, ctrl, &vr, s, rec)
}
