//! The closed loop of the packaged FMUs driven by the `fmi` crate (rust-fmi's importer,
//! written independently of this project: its own unzipping, XML schema, bindgen
//! bindings and libloading), in FMI 2.0 and in FMI 3.0, against the project's own
//! master (`cosim::closed_loop::run_fmus`, `cosim::closed_loop3::run_fmus3`) on the
//! same scenario: equal to the bit, step for step (same calls, same arithmetic in the
//! FMUs; the importer only moves the numbers).
//!
//! Scenario: fault 1 of the paper (a 12 N.m bias on actuator 1 from t = 10 s), the arm
//! starting on the reference, 11 s at h = 1 ms: before and after the fault, with its
//! detection.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation as _, Common as _, Fmi3Model as _, GetSet as _};
use fmi::traits::FmiImport as _;
use cosim::closed_loop::{Scenario, Trace};

const STOP: f64 = 11.0;
const H: f64 = 1e-3;

fn scenario() -> Scenario {
    let mut s = Scenario::paper()
        .plant("fault_scenario", "paper1")
        .on_reference();
    s.stop_time = STOP;
    s.step = H;
    s
}

/// The initial velocity of joint 2 that [`Scenario::on_reference`] sets.
fn qd0_2(s: &Scenario) -> f64 {
    s.plant
        .iter()
        .find(|(n, _)| n == "qd0[2]")
        .and_then(|(_, v)| v.parse().ok())
        .expect("on_reference sets qd0[2]")
}

/// Time, the plant's q and qd, the controller's tau and fault_detected, per step.
#[derive(Debug, Default, PartialEq)]
struct Record {
    time: Vec<f64>,
    q: Vec<[f64; 3]>,
    qd: Vec<[f64; 3]>,
    tau: Vec<[f64; 3]>,
    detected: Vec<[bool; 3]>,
}

impl Record {
    fn push(&mut self, t: f64, y: &[f64; 6], tau: &[f64], d: [bool; 3]) {
        self.time.push(t);
        self.q.push([y[0], y[1], y[2]]);
        self.qd.push([y[3], y[4], y[5]]);
        self.tau.push([tau[0], tau[1], tau[2]]);
        self.detected.push(d);
    }

    fn of(trace: &Trace) -> Record {
        assert!(trace.stopped.is_none(), "{:?}", trace.stopped);
        Record {
            time: trace.time.clone(),
            q: trace.q.clone(),
            qd: trace.qd.clone(),
            tau: trace.tau.clone(),
            detected: trace.detected.clone(),
        }
    }

    /// Equal to the bit (f64 bit patterns, so -0.0 and 0.0 differ), with the first
    /// step that differs when they do not.
    fn assert_bit_equal(&self, other: &Record, what: &str) {
        assert_eq!(self.time.len(), other.time.len(), "{what}: steps");
        let bits3 = |v: &[f64; 3]| v.map(f64::to_bits);
        for k in 0..self.time.len() {
            let same = self.time[k].to_bits() == other.time[k].to_bits()
                && bits3(&self.q[k]) == bits3(&other.q[k])
                && bits3(&self.qd[k]) == bits3(&other.qd[k])
                && bits3(&self.tau[k]) == bits3(&other.tau[k])
                && self.detected[k] == other.detected[k];
            assert!(
                same,
                "{what}: step {k} (t = {}) differs: fmi crate q {:?} tau {:?}, project {:?} {:?}",
                self.time[k], self.q[k], self.tau[k], other.q[k], other.tau[k]
            );
        }
    }

    /// What the scenario must show, whoever drives it: the fault on actuator 1 detected
    /// soon after 10 s and never before.
    fn assert_fault_1_detected(&self) {
        let first = self
            .detected
            .iter()
            .position(|d| d[0])
            .expect("fault 1 detected");
        let t = self.time[first];
        assert!((10.0..10.05).contains(&t), "detected at {t}");
        assert!(self.q.iter().flatten().all(|x| x.is_finite()));
    }
}

fn fmi2_vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .value_reference
}

fn fmi2_vrs(import: &Fmi2Import, names: &[String]) -> Vec<u32> {
    names.iter().map(|n| fmi2_vr(import, n)).collect()
}

fn elements(base: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{base}[{i}]")).collect()
}

/// The FMI 2.0 loop of the interface page (read q, qd; set them on the controller; read
/// tau and the flags; set tau on the plant; step both), through the `fmi` crate.
fn fmi2_loop(s: &Scenario, fault_scenario: i32) -> Record {
    let (plant_path, ctrl_path) = (
        fmu_build::fmu_path(&fmu_build::PUMA560),
        fmu_build::fmu_path(&fmu_build::AFTC),
    );
    let plant_import: Fmi2Import = fmi::import::from_path(&plant_path).expect("Puma560.fmu");
    let ctrl_import: Fmi2Import = fmi::import::from_path(&ctrl_path).expect("Aftc.fmu");
    let mut plant = plant_import
        .instantiate_cs("plant", false, false)
        .expect("plant");
    let mut ctrl = ctrl_import
        .instantiate_cs("controller", false, false)
        .expect("controller");
    plant
        .set_integer(
            &[fmi2_vr(&plant_import, "fault_scenario")],
            &[fault_scenario],
        )
        .expect("fault_scenario");
    plant
        .set_real(&[fmi2_vr(&plant_import, "qd0[2]")], &[qd0_2(s)])
        .expect("qd0[2]");
    for inst in [&mut plant, &mut ctrl] {
        inst.setup_experiment(None, 0.0, Some(s.stop_time))
            .expect("setup");
        inst.enter_initialization_mode().expect("enter");
        inst.exit_initialization_mode().expect("exit");
    }
    let plant_out = fmi2_vrs(&plant_import, &[elements("q"), elements("qd")].concat());
    let plant_tau = fmi2_vrs(&plant_import, &elements("tau"));
    let ctrl_in = fmi2_vrs(&ctrl_import, &[elements("q"), elements("qd")].concat());
    let ctrl_tau = fmi2_vrs(&ctrl_import, &elements("tau"));
    let detected = fmi2_vrs(&ctrl_import, &elements("fault_detected"));
    let (mut y, mut tau, mut d) = ([0.0; 6], [0.0; 3], [0; 3]);
    let mut record = Record::default();
    let n = s.steps();
    let mut t = 0.0;
    for k in 0..n {
        let (h, next) = s.step_from(k, n, t);
        plant.get_real(&plant_out, &mut y).expect("q, qd");
        ctrl.set_real(&ctrl_in, &y).expect("controller q, qd");
        ctrl.get_real(&ctrl_tau, &mut tau).expect("tau");
        ctrl.get_boolean(&detected, &mut d).expect("fault_detected");
        plant.set_real(&plant_tau, &tau).expect("plant tau");
        record.push(t, &y, &tau, d.map(|b| b != 0));
        plant.do_step(t, h, true).expect("plant step");
        ctrl.do_step(t, h, true).expect("controller step");
        t = next;
    }
    plant.terminate().expect("terminate");
    ctrl.terminate().expect("terminate");
    record
}

fn fmi3_vr(import: &Fmi3Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .iter_abstract()
        .find(|v| v.name() == name)
        .unwrap_or_else(|| panic!("{name} is not an FMI 3.0 variable"))
        .value_reference()
}

/// The value reference of an FMI 3.0 Enumeration variable. The `fmi` crate's schema
/// (0.8) has no Enumeration variables and passes over them, so this one name comes
/// from the plant's committed modelDescription.xml (the packager refuses to package
/// when it differs from the archive's) through the project's reader; the calls still
/// go through the `fmi` crate.
fn fmi3_enumeration_vr(name: &str) -> u32 {
    let path = fmu_build::workspace_root().join("modelDescription/fmi3/Puma560.xml");
    let xml = std::fs::read_to_string(&path).expect("modelDescription/fmi3/Puma560.xml");
    fmi3_host::ModelInfo3::parse(&xml)
        .expect("the plant's FMI 3.0 description")
        .vr(name)
        .expect("an Enumeration variable of the plant")
}

/// The same loop on the FMI 3.0 FMUs: one value reference per array.
fn fmi3_loop(s: &Scenario, fault_scenario: i64) -> Record {
    let (plant_path, ctrl_path) = (
        fmu_build::fmi3::fmu3_path(&fmu_build::fmi3::PUMA560),
        fmu_build::fmi3::fmu3_path(&fmu_build::fmi3::AFTC),
    );
    let plant_import: Fmi3Import = fmi::import::from_path(&plant_path).expect("Puma560.fmu 3.0");
    let ctrl_import: Fmi3Import = fmi::import::from_path(&ctrl_path).expect("Aftc.fmu 3.0");
    let mut plant = plant_import
        .instantiate_cs("plant", false, false, false, false, &[])
        .expect("plant");
    let mut ctrl = ctrl_import
        .instantiate_cs("controller", false, false, false, false, &[])
        .expect("controller");
    plant
        .set_int64(&[fmi3_enumeration_vr("fault_scenario")], &[fault_scenario])
        .expect("fault_scenario");
    plant
        .set_float64(&[fmi3_vr(&plant_import, "qd0")], &[0.0, qd0_2(s), 0.0])
        .expect("qd0");
    for inst in [&mut plant, &mut ctrl] {
        inst.enter_initialization_mode(None, 0.0, Some(s.stop_time))
            .expect("enter");
        inst.exit_initialization_mode().expect("exit");
    }
    let plant_out = [fmi3_vr(&plant_import, "q"), fmi3_vr(&plant_import, "qd")];
    let plant_tau = [fmi3_vr(&plant_import, "tau")];
    let ctrl_in = [fmi3_vr(&ctrl_import, "q"), fmi3_vr(&ctrl_import, "qd")];
    let ctrl_tau = [fmi3_vr(&ctrl_import, "tau")];
    let detected = [fmi3_vr(&ctrl_import, "fault_detected")];
    let (mut y, mut tau, mut d) = ([0.0; 6], [0.0; 3], [false; 3]);
    let mut record = Record::default();
    let n = s.steps();
    let mut t = 0.0;
    for k in 0..n {
        let h = if k + 1 == n { s.stop_time - t } else { s.step };
        plant.get_float64(&plant_out, &mut y).expect("q, qd");
        ctrl.set_float64(&ctrl_in, &y).expect("controller q, qd");
        ctrl.get_float64(&ctrl_tau, &mut tau).expect("tau");
        ctrl.get_boolean(&detected, &mut d).expect("fault_detected");
        plant.set_float64(&plant_tau, &tau).expect("plant tau");
        record.push(t, &y, &tau, d);
        for inst in [&mut plant, &mut ctrl] {
            let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
            inst.do_step(
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
            .expect("step");
            assert!(
                !terminate && !early,
                "a step of the healthy run ended early"
            );
        }
        t = (k + 1) as f64 * s.step;
    }
    plant.terminate().expect("terminate");
    ctrl.terminate().expect("terminate");
    record
}

#[test]
fn the_fmi_crate_drives_the_fmi2_loop_to_the_projects_results() {
    let (plant, ctrl) = fmu_build::packaged_fmus();
    let s = scenario();
    let project = cosim::closed_loop::run_fmus(plant, ctrl, &s).expect("project loop");
    let project = Record::of(&project);
    let paper1 = plant
        .info
        .enum_value("fault_scenario", "paper1")
        .expect("an item");
    let theirs = fmi2_loop(&s, paper1);
    theirs.assert_bit_equal(&project, "FMI 2.0");
    theirs.assert_fault_1_detected();
}

#[test]
fn the_fmi_crate_drives_the_fmi3_loop_to_the_projects_results() {
    fmu_build::ensure_packaged();
    let load =
        |spec| fmi3_host::Fmu3::load(&fmu_build::fmi3::fmu3_path(spec)).expect("an FMI 3.0 FMU");
    let (plant, ctrl) = (
        load(&fmu_build::fmi3::PUMA560),
        load(&fmu_build::fmi3::AFTC),
    );
    let s = scenario();
    let project = cosim::closed_loop3::run_fmus3(&plant, &ctrl, &s).expect("project loop");
    let project = Record::of(&project);
    let paper1 = fmu_build::packaged_fmus()
        .0
        .info
        .enum_value("fault_scenario", "paper1")
        .expect("an item");
    let theirs = fmi3_loop(&s, paper1.into());
    theirs.assert_bit_equal(&project, "FMI 3.0");
    theirs.assert_fault_1_detected();
    // And the FMI 3.0 loop is the FMI 2.0 loop (same model code, same arithmetic).
    let (plant2, ctrl2) = fmu_build::packaged_fmus();
    let fmi2 = cosim::closed_loop::run_fmus(plant2, ctrl2, &s).expect("FMI 2.0 loop");
    theirs.assert_bit_equal(&Record::of(&fmi2), "FMI 3.0 against FMI 2.0");
}
