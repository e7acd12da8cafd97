//! Rules of the FMU Compliance Checker (fmuCheck, modelica-tools) that fmpy's and
//! the FMU Manipulation Toolbox's validators do not cover, for both packaged FMUs:
//!
//! - the binary exports exactly the 34 common and Co-Simulation fmi2 functions, and
//!   the 10 Model Exchange ones when the description declares Model Exchange (the
//!   plant), and nothing else (Model Exchange's own rules: `compliance_me.rs`);
//! - fmi2GetVersion is "2.0" and fmi2GetTypesPlatform "default", as the model
//!   description's fmiVersion says;
//! - the checker's calling sequence (instantiate, setup, enter, exit, steps of the
//!   default experiment's step size to its stop time, terminate, free) runs to the
//!   end with finite outputs;
//! - a run with an input file (CSV, the checker's `-i`): Real inputs interpolated
//!   linearly between rows and held before the first and after the last, set at each
//!   communication point before the step, as fmuCheck does;
//! - every start value of the model description reads back with fmi2Get* in
//!   initialization mode and after it (parameters) exactly as the XML writes it.
//!
//! No compliance checker installs from a package registry here (PyPI has no
//! `fmu-check`, `fmucheck` or `fmu-compliance-checker`; fmpy has none), so these
//! rules are implemented here.

use fmi2_export::ffi::Fmi2Status;
use fmi2_host::{Fmu, Instance, Kind, FUNCTION_NAMES, MODEL_EXCHANGE_FUNCTION_NAMES};
use fmu_build::{AFTC, PUMA560};
use std::collections::BTreeSet;
use std::ffi::CStr;

use compliance::support::{exported_symbols, load};

/// The value of attribute `name` in the first tag of `text` that has it.
fn attribute<'a>(text: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = text.find(&key)? + key.len();
    let end = text[start..].find('"')? + start;
    Some(&text[start..end])
}

#[test]
fn exports_exactly_the_fmi2_functions_of_the_declared_interfaces() {
    for spec in [PUMA560, AFTC] {
        let fmu = load(&spec);
        let so = fmu
            .dir
            .join("binaries/linux64")
            .join(format!("{}.so", spec.model_identifier()));
        let symbols = exported_symbols(&so);
        let exported: BTreeSet<String> = symbols.keys().cloned().collect();
        let mut expected: BTreeSet<String> = FUNCTION_NAMES.map(String::from).into();
        assert_eq!(expected.len(), 34);
        let declares_me = fmu.info.xml.contains("<ModelExchange ");
        assert_eq!(declares_me, spec.model_exchange());
        if declares_me {
            expected.extend(MODEL_EXCHANGE_FUNCTION_NAMES.map(String::from));
        }
        let missing: Vec<_> = expected.difference(&exported).collect();
        let extra: Vec<_> = exported.difference(&expected).collect();
        assert!(
            missing.is_empty() && extra.is_empty(),
            "{}: missing {missing:?}, extra {extra:?}",
            spec.model_identifier()
        );
        // Every one is a function (text), none data.
        for (name, kind) in &symbols {
            if name.starts_with("fmi2") {
                assert_eq!(kind, "T", "{name} is a function");
            }
        }
    }
}

#[test]
fn version_and_types_platform() {
    for spec in [PUMA560, AFTC] {
        let fmu = load(&spec);
        let f = &fmu.functions;
        let version = unsafe { CStr::from_ptr((f.fmi2GetVersion)()) };
        let platform = unsafe { CStr::from_ptr((f.fmi2GetTypesPlatform)()) };
        assert_eq!(version.to_str(), Ok("2.0"));
        assert_eq!(platform.to_str(), Ok("default"));
        let root = &fmu.info.xml[fmu.info.xml.find("<fmiModelDescription").unwrap()..];
        assert_eq!(attribute(root, "fmiVersion"), Some("2.0"));
        // Callable before any instance exists, and any number of times.
        for _ in 0..3 {
            assert_eq!(unsafe { CStr::from_ptr((f.fmi2GetVersion)()) }, version);
        }
    }
}

/// The default experiment of the model description.
fn default_experiment(fmu: &Fmu) -> (f64, f64, f64) {
    let xml = &fmu.info.xml;
    let tag = &xml[xml.find("<DefaultExperiment").expect("a DefaultExperiment")..];
    let tag = &tag[..tag.find("/>").unwrap()];
    let num = |n| attribute(tag, n).unwrap().parse::<f64>().unwrap();
    (num("startTime"), num("stopTime"), num("stepSize"))
}

/// Value references of the Real outputs, in value-reference order.
fn real_outputs(fmu: &Fmu) -> Vec<u32> {
    fmu.info
        .variables
        .values()
        .filter(|v| v.causality == "output" && v.kind == Kind::Real)
        .map(|v| v.value_reference)
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect()
}

/// The checker's simulation: instantiate, setup (start, stop), enter, exit, steps
/// of `h` with the last one shortened to end at the stop time, terminate, free.
/// `inputs(t)` gives the Real inputs set at each communication point. Returns the
/// time reached and the outputs after each step.
fn checker_run(
    fmu: &Fmu,
    inputs: &dyn Fn(f64) -> Vec<(u32, f64)>,
    (start, stop, h): (f64, f64, f64),
) -> (f64, Vec<Vec<f64>>) {
    let mut inst = fmu.instantiate("fmuCheck", false).unwrap();
    inst.setup_experiment(start, Some(stop)).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let outs = real_outputs(fmu);
    let mut y = vec![0.0; outs.len()];
    let mut rows = Vec::new();
    inst.get_real(&outs, &mut y).unwrap();
    rows.push(y.clone());
    let mut t = start;
    let mut k = 0u64;
    while t < stop - 1e-9 * h {
        let step = (start + (k + 1) as f64 * h).min(stop) - t;
        for (vr, x) in inputs(t) {
            inst.set_real(&[vr], &[x]).unwrap();
        }
        inst.do_step(t, step)
            .unwrap_or_else(|e| panic!("{}: step at t = {t}: {e}", fmu.info.model_identifier));
        k += 1;
        t = start + k as f64 * h;
        if t > stop {
            t = stop;
        }
        inst.get_real(&outs, &mut y).unwrap();
        assert!(
            y.iter().all(|x| x.is_finite()),
            "{}: non-finite output at t = {t}",
            fmu.info.model_identifier
        );
        rows.push(y.clone());
    }
    inst.terminate().unwrap();
    drop(inst); // fmi2FreeInstance
    (t, rows)
}

#[test]
fn default_experiment_calling_sequence_runs_to_the_stop_time() {
    for spec in [PUMA560, AFTC] {
        let fmu = load(&spec);
        let experiment = default_experiment(&fmu);
        let (start, stop, h) = experiment;
        assert!(stop > start && h > 0.0);
        let (t, rows) = checker_run(&fmu, &|_| Vec::new(), experiment);
        assert!(
            (t - stop).abs() < 1e-12,
            "{}: ended at {t}",
            spec.model_identifier()
        );
        assert_eq!(rows.len() as f64, ((stop - start) / h).round() + 1.0);
    }
}

/// fmuCheck's input file: a header of names, rows of numbers, ',' separated.
struct InputFile {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl InputFile {
    fn parse(text: &str) -> InputFile {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let names = lines
            .next()
            .unwrap()
            .split(',')
            .map(|s| s.trim().trim_matches('"').to_string())
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|x| x.trim().parse().unwrap()).collect())
            .collect();
        InputFile { names, rows }
    }

    /// Column `c` at time `t`: linear between rows, held outside them.
    fn interpolate(&self, c: usize, t: f64) -> f64 {
        let rows = &self.rows;
        if t <= rows[0][0] {
            return rows[0][c];
        }
        for w in rows.windows(2) {
            let (a, b) = (&w[0], &w[1]);
            if t < b[0] {
                if b[0] == a[0] {
                    return b[c];
                }
                return a[c] + (t - a[0]) * (b[c] - a[c]) / (b[0] - a[0]);
            }
        }
        rows[rows.len() - 1][c]
    }
}

#[test]
fn input_file_interpolated_as_the_checker_does() {
    let fmu = load(&PUMA560);
    // An input file as a user would write it for fmuCheck -i: a ramp, a jump (two
    // rows at one time) and a hold after the last row.
    let csv = "time,tau[1],tau[2],tau[3]\n\
               0.0,0.0,30.0,0.0\n\
               0.25,10.0,35.0,-2.0\n\
               0.5,-5.0,35.0,4.0\n\
               0.5,5.0,20.0,4.0\n\
               0.8,0.0,25.0,1.0\n";
    let dir = std::env::temp_dir().join(format!("fmucheck-input-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("input.csv");
    std::fs::write(&file, csv).unwrap();
    let input = InputFile::parse(&std::fs::read_to_string(&file).unwrap());
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(input.names[0], "time");
    let columns: Vec<(usize, u32)> = input.names[1..]
        .iter()
        .enumerate()
        .map(|(i, n)| (i + 1, fmu.info.vr(n).unwrap()))
        .collect();
    let set = |t: f64| -> Vec<(u32, f64)> {
        columns
            .iter()
            .map(|&(c, vr)| (vr, input.interpolate(c, t)))
            .collect()
    };
    let (h, stop) = (1e-3, 1.0);
    let (t, rows) = checker_run(&fmu, &set, (0.0, stop, h));
    assert!((t - stop).abs() < 1e-12);

    // The same inputs into the physics crate directly (the plant's defaults:
    // uncertainty on, no fault, at rest at 0, substeps of at most 1 ms).
    let plant = puma560::Plant::new(true, puma560::FaultScenario::None);
    let mut s = puma560::State::default();
    let q = fmu.info.vr3("q").unwrap();
    let outs = real_outputs(&fmu);
    let col: Vec<usize> = q
        .iter()
        .map(|vr| outs.iter().position(|o| o == vr).unwrap())
        .collect();
    for k in 0..1000 {
        let tk = k as f64 * h;
        let tau: Vec<f64> = (1..=3).map(|c| input.interpolate(c, tk)).collect();
        let tau = puma560::Vec3::new(tau[0], tau[1], tau[2]);
        s = plant.step(tk, &s, &tau, h, 1e-3).unwrap();
        for (j, &c) in col.iter().enumerate() {
            let (fmu_q, direct) = (rows[k + 1][c], s.q[j]);
            assert!(
                (fmu_q - direct).abs() <= 1e-12 * direct.abs().max(1.0),
                "t = {}: q[{}] {fmu_q:e} vs {direct:e}",
                tk + h,
                j + 1
            );
        }
    }
    // The interpolation itself: the ramp's midpoint, the jump, the hold.
    assert_eq!(input.interpolate(1, 0.125), 5.0);
    assert_eq!(input.interpolate(1, 0.5), 5.0);
    assert_eq!(input.interpolate(2, 2.0), 25.0);
}

/// (name, value reference, kind, start text) of every variable with a start value.
fn start_values(fmu: &Fmu) -> Vec<(String, u32, Kind, String)> {
    let mut out = Vec::new();
    for chunk in fmu.info.xml.split("<ScalarVariable").skip(1) {
        let chunk = &chunk[..chunk.find("</ScalarVariable>").unwrap_or(chunk.len())];
        let tag = &chunk[..chunk.find('>').unwrap()];
        let name = attribute(tag, "name").unwrap().to_string();
        let element = &chunk[tag.len() + 1..];
        if let Some(start) = attribute(element, "start") {
            let v = fmu.info.variable(&name).unwrap();
            out.push((name, v.value_reference, v.kind, start.to_string()));
        }
    }
    out
}

fn check_starts(inst: &mut Instance<'_>, starts: &[(String, u32, Kind, String)], when: &str) {
    for (name, vr, kind, start) in starts {
        match kind {
            Kind::Real => {
                let mut x = [f64::NAN];
                inst.get_real(&[*vr], &mut x).unwrap();
                let want: f64 = start.parse().unwrap();
                assert_eq!(
                    x[0].to_bits(),
                    want.to_bits(),
                    "{when}: {name} = {} vs start {start}",
                    x[0]
                );
            }
            Kind::Integer | Kind::Enumeration => {
                let mut x = [i32::MIN];
                inst.get_integer(&[*vr], &mut x).unwrap();
                assert_eq!(x[0], start.parse::<i32>().unwrap(), "{when}: {name}");
            }
            Kind::Boolean => {
                let mut x = [false];
                inst.get_boolean(&[*vr], &mut x).unwrap();
                let want = matches!(start.as_str(), "true" | "1");
                assert_eq!(x[0], want, "{when}: {name} vs start {start}");
            }
        }
    }
}

#[test]
fn start_values_read_back_as_the_model_description_writes_them() {
    for spec in [PUMA560, AFTC] {
        let fmu = load(&spec);
        let starts = start_values(&fmu);
        assert!(
            starts.len() > 20,
            "{}: {} start values",
            spec.model_identifier(),
            starts.len()
        );
        let mut inst = fmu.instantiate("starts", false).unwrap();
        inst.setup_experiment(0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        check_starts(&mut inst, &starts, "initialization mode");
        inst.exit_initialization_mode().unwrap();
        check_starts(&mut inst, &starts, "after initialization");
        // Outputs: fmi2GetReal answers for each (fmi2OK, finite) right after init.
        let outs = real_outputs(&fmu);
        let mut y = vec![f64::NAN; outs.len()];
        inst.get_real(&outs, &mut y).unwrap();
        assert!(y.iter().all(|x| x.is_finite()));
        let st = unsafe { (inst.f().fmi2Terminate)(inst.component) };
        assert_eq!(st, Fmi2Status::Ok);
    }
}
