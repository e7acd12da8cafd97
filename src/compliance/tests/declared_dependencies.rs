//! The dependencies the packaged FMUs declare in ModelStructure (Outputs and
//! InitialUnknowns) against what their binaries do, through the C ABI: perturb each
//! known (input, parameter) from several base settings and see which outputs move.
//!
//! - An output declared independent of a known must never move when it is perturbed
//!   (the declaration a master relies on to order the calls and break loops).
//! - A declared dependency must move the output in at least one of the settings, as
//!   far as that is meaningful: a flag (Boolean) need not flip for a small change,
//!   and at initialization the controller's outputs name every parameter of its
//!   configuration (which ones act depends on the structural choices, see
//!   `AftcFmu`) and the diagnosis names inputs that act only once a sample has been
//!   measured, so there only the command's inputs are checked this way.

use fmi2_export::ffi::Fmi2Status;
use fmi2_host::{Fmu, Instance, Kind};
use std::collections::{BTreeMap, BTreeSet};
use std::ffi::c_void;
use std::ptr::null_mut;

const H: f64 = 1e-3;

/// One `<Unknown>` of ModelStructure: the output's name and the names it depends on
/// (`None`: the attribute is missing, "depends on everything").
type Declared = BTreeMap<String, Option<BTreeSet<String>>>;

fn attribute<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let start = tag.find(&key)? + key.len();
    Some(&tag[start..start + tag[start..].find('"')?])
}

/// The variables in index order and the two lists of ModelStructure.
fn model_structure(xml: &str) -> (Vec<String>, Declared, Declared) {
    let names: Vec<String> = xml
        .split("<ScalarVariable")
        .skip(1)
        .map(|c| attribute(c, "name").expect("name").to_string())
        .collect();
    let list = |element: &str| {
        let open = format!("<{element}>");
        let close = format!("</{element}>");
        let body = &xml[xml.find(&open).unwrap_or_else(|| panic!("no {element}"))..];
        let body = &body[..body.find(&close).expect("closed")];
        let mut declared = Declared::new();
        let mut last = 0;
        for u in body.split("<Unknown").skip(1) {
            let tag = &u[..u.find("/>").expect("empty element")];
            let index: usize = attribute(tag, "index").unwrap().parse().unwrap();
            assert!(index > last, "{element}: indices ascend");
            last = index;
            let deps = attribute(tag, "dependencies").map(|d| {
                let idx: Vec<usize> = d.split_whitespace().map(|x| x.parse().unwrap()).collect();
                assert!(
                    idx.windows(2).all(|w| w[0] < w[1]),
                    "{element}: dependencies ascend"
                );
                let kinds: Vec<&str> = attribute(tag, "dependenciesKind")
                    .expect("dependenciesKind with dependencies")
                    .split_whitespace()
                    .collect();
                assert_eq!(kinds.len(), idx.len(), "{element}: one kind per dependency");
                assert!(kinds.iter().all(|k| *k == "dependent"));
                idx.iter().map(|i| names[i - 1].clone()).collect()
            });
            declared.insert(names[index - 1].clone(), deps);
        }
        declared
    };
    let outputs = list("Outputs");
    let initial = list("InitialUnknowns");
    (names, outputs, initial)
}

/// A setting: parameters (by name, as text) and the value every input gets.
struct Setting {
    name: &'static str,
    start_time: f64,
    parameters: Vec<(&'static str, &'static str)>,
    inputs: Vec<(&'static str, f64)>,
    /// At the communication point, leave the inputs as the last step had them (a
    /// Jacobi master reads before it sets).
    hold: bool,
}

fn instance<'a>(fmu: &'a Fmu, s: &Setting) -> Instance<'a> {
    let mut c = fmu.instantiate(s.name, false).expect("instantiate");
    for (n, v) in &s.parameters {
        c.set_by_name(n, v)
            .unwrap_or_else(|e| panic!("{}: {e}", s.name));
    }
    for (n, x) in &s.inputs {
        c.set_by_name(n, &x.to_string()).unwrap();
    }
    c.setup_experiment(s.start_time, None).unwrap();
    c
}

/// The outputs by name, as bits (Booleans as 0/1).
fn read_outputs(
    fmu: &Fmu,
    c: &mut Instance<'_>,
) -> Result<BTreeMap<String, u64>, fmi2_host::CallError> {
    let mut out = BTreeMap::new();
    for (name, v) in fmu
        .info
        .variables
        .iter()
        .filter(|(_, v)| v.causality == "output")
    {
        let vr = [v.value_reference];
        let bits = if v.kind == Kind::Boolean {
            let mut b = [false];
            c.get_boolean(&vr, &mut b)?;
            b[0] as u64
        } else {
            let mut y = [0.0];
            c.get_real(&vr, &mut y)?;
            y[0].to_bits()
        };
        out.insert(name.clone(), bits);
    }
    Ok(out)
}

/// The values a known is perturbed to from its current value.
fn perturbations(fmu: &Fmu, c: &mut Instance<'_>, name: &str) -> Vec<String> {
    let v = fmu.info.variable(name).unwrap().clone();
    let vr = [v.value_reference];
    match v.kind {
        Kind::Real => {
            let mut x = [0.0];
            c.get_real(&vr, &mut x).unwrap();
            let x = x[0];
            let d = 0.05 * x.abs().max(1.0);
            // Upward and downward (a bound may refuse one), and an odd integer two up
            // (exponents such as l, p are odd integers).
            [x + d, x - d, x + 2.0]
                .iter()
                .map(|y| y.to_string())
                .collect()
        }
        Kind::Boolean => {
            let mut b = [false];
            c.get_boolean(&vr, &mut b).unwrap();
            vec![(!b[0]).to_string()]
        }
        Kind::Enumeration | Kind::Integer => {
            let mut i = [0];
            c.get_integer(&vr, &mut i).unwrap();
            let t = v.declared_type.expect("enumerations only");
            fmu.info.enumerations[&t]
                .iter()
                .filter(|(_, value)| **value != i[0])
                .map(|(item, _)| item.clone())
                .collect()
        }
    }
}

/// For each known: the outputs that moved when it was perturbed.
type Moved = BTreeMap<String, BTreeSet<String>>;

fn moved(base: &BTreeMap<String, u64>, now: &BTreeMap<String, u64>) -> BTreeSet<String> {
    base.iter()
        .filter(|(n, b)| now[n.as_str()] != **b)
        .map(|(n, _)| n.clone())
        .collect()
}

/// At initialization: the knowns are the inputs and the parameters (initial exact);
/// each is perturbed in initialization mode and the outputs are read there.
fn at_initialization(fmu: &Fmu, s: &Setting, knowns: &[String], into: &mut Moved) {
    let mut base = instance(fmu, s);
    base.enter_initialization_mode().unwrap();
    let reference = read_outputs(fmu, &mut base).unwrap_or_else(|e| panic!("{}: {e}", s.name));
    for k in knowns {
        for value in perturbations(fmu, &mut base, k) {
            let mut c = instance(fmu, s);
            c.enter_initialization_mode().unwrap();
            if c.set_by_name(k, &value).is_err() {
                continue; // outside a declared range
            }
            // An invalid combination is refused when computing: not a movement.
            if let Ok(now) = read_outputs(fmu, &mut c) {
                into.entry(k.clone())
                    .or_default()
                    .extend(moved(&reference, &now));
            }
        }
    }
}

fn get_state(c: &Instance<'_>) -> *mut c_void {
    let mut s = null_mut();
    assert_eq!(
        unsafe { (c.f().fmi2GetFMUstate)(c.component, &mut s) },
        Fmi2Status::Ok
    );
    s
}

fn set_state(c: &Instance<'_>, s: *mut c_void) {
    assert_eq!(
        unsafe { (c.f().fmi2SetFMUstate)(c.component, s) },
        Fmi2Status::Ok
    );
}

/// At a communication point after `steps` steps with slowly varying inputs: each
/// input is perturbed from the same FMU state and the outputs are read.
fn at_communication_point(
    fmu: &Fmu,
    s: &Setting,
    steps: usize,
    inputs: &[String],
    into: &mut Moved,
) {
    let mut c = instance(fmu, s);
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    let set_inputs = |c: &mut Instance<'_>, t: f64| {
        for (k, (n, x)) in s.inputs.iter().enumerate() {
            let y = x + 0.01 * (t * (3.0 + k as f64)).sin();
            c.set_by_name(n, &y.to_string()).unwrap();
        }
    };
    for k in 0..steps {
        let t = s.start_time + k as f64 * H;
        set_inputs(&mut c, t);
        c.do_step(t, H)
            .unwrap_or_else(|e| panic!("{}: {e}", s.name));
    }
    if !s.hold {
        set_inputs(&mut c, s.start_time + steps as f64 * H);
    }
    let state = get_state(&c);
    let reference = read_outputs(fmu, &mut c).unwrap();
    for k in inputs {
        for value in perturbations(fmu, &mut c, k) {
            set_state(&c, state);
            c.set_by_name(k, &value).unwrap();
            let now = read_outputs(fmu, &mut c).unwrap_or_else(|e| panic!("{}: {k}: {e}", s.name));
            into.entry(k.clone())
                .or_default()
                .extend(moved(&reference, &now));
        }
    }
    let mut st = state;
    unsafe { (c.f().fmi2FreeFMUstate)(c.component, &mut st) };
}

/// Checks `moved` against `declared`; `reverse` says which declared pairs must be
/// seen moving (output, known).
fn check(
    what: &str,
    declared: &Declared,
    moved: &Moved,
    knowns: &[String],
    reverse: impl Fn(&str, &str) -> bool,
) {
    let mut problems = Vec::new();
    for (output, deps) in declared {
        let deps = deps
            .as_ref()
            .unwrap_or_else(|| panic!("{what}: {output} declares no dependencies"));
        for k in knowns {
            let did = moved.get(k).is_some_and(|m| m.contains(output));
            let says = deps.contains(k);
            if did && !says {
                problems.push(format!("{output} moves with {k}, declared independent"));
            }
            if says && !did && reverse(output, k) {
                problems.push(format!(
                    "{output} is declared to depend on {k}, never moved"
                ));
            }
        }
    }
    assert!(problems.is_empty(), "{what}:\n{}", problems.join("\n"));
}

fn knowns(fmu: &Fmu, names: &[String], initial: bool) -> Vec<String> {
    names
        .iter()
        .filter(|n| {
            let c = &fmu.info.variables[n.as_str()].causality;
            c == "input" || initial && c == "parameter"
        })
        .cloned()
        .collect()
}

#[test]
fn the_plant_declares_what_its_outputs_depend_on() {
    let fmu = &fmu_build::packaged_fmus().0;
    let (names, outputs, initial) = model_structure(&fmu.info.xml);
    let torque = vec![("tau[1]", 10.0), ("tau[2]", 5.0), ("tau[3]", -3.0)];
    let custom = Setting {
        name: "custom faults acting at the start",
        start_time: 1.0,
        parameters: vec![
            ("q0[1]", "0.1"),
            ("q0[2]", "0.3"),
            ("q0[3]", "-0.2"),
            ("qd0[1]", "0.5"),
            ("qd0[2]", "-0.2"),
            ("qd0[3]", "0.1"),
            ("encoder_resolution", "0.001"),
            ("fault_scenario", "custom"),
            ("fault[1].kind", "bias"),
            ("fault[1].time", "0.5"),
            ("fault[1].value", "3"),
            ("fault[1].rate", "5"),
            ("fault[2].kind", "gain"),
            ("fault[2].time", "0.5"),
            ("fault[2].value", "-0.5"),
            ("fault[2].rate", "5"),
            ("fault[3].kind", "bias"),
            ("fault[3].time", "0.5"),
            ("fault[3].value", "2"),
            ("fault[3].rate", "5"),
        ],
        inputs: torque.clone(),
        hold: false,
    };
    let paper2 = Setting {
        name: "paper2 acting at the start",
        start_time: 25.0,
        parameters: vec![
            ("q0[1]", "0.1"),
            ("q0[2]", "0.3"),
            ("fault_scenario", "paper2"),
        ],
        inputs: torque.clone(),
        hold: false,
    };
    let init_knowns = knowns(fmu, &names, true);
    let mut m = Moved::new();
    for setting in [&custom, &paper2] {
        at_initialization(fmu, setting, &init_knowns, &mut m);
    }
    check(
        "Puma560 InitialUnknowns",
        &initial,
        &m,
        &init_knowns,
        |_, _| true,
    );
    // q and qd at initialization: on q0 (quantized), qd0 and the encoder only.
    assert_eq!(
        initial["q[1]"].as_ref().unwrap(),
        &BTreeSet::from(["q0[1]".to_string(), "encoder_resolution".to_string()])
    );
    assert_eq!(
        initial["qd[3]"].as_ref().unwrap(),
        &BTreeSet::from(["qd0[3]".to_string()])
    );

    let inputs = knowns(fmu, &names, false);
    let mut m = Moved::new();
    for setting in [&custom, &paper2] {
        at_communication_point(fmu, setting, 20, &inputs, &mut m);
    }
    check("Puma560 Outputs", &outputs, &m, &inputs, |_, _| true);
    // q, qd depend on no input: only on the continuous states (knowns of Model
    // Exchange, which the same description declares).
    let states: BTreeSet<String> = ["q", "qd"]
        .iter()
        .flat_map(|s| (1..=3).map(move |i| format!("{s}[{i}]")))
        .collect();
    for i in 1..=3 {
        for output in [format!("q[{i}]"), format!("qd[{i}]")] {
            assert_eq!(outputs[&output].as_ref().unwrap(), &states, "{output}");
        }
    }
}

#[test]
fn the_controller_declares_what_its_outputs_depend_on() {
    let fmu = &fmu_build::packaged_fmus().1;
    let (names, outputs, initial) = model_structure(&fmu.info.xml);
    let measured = vec![
        ("q[1]", 0.05),
        ("q[2]", -0.1),
        ("q[3]", 0.2),
        ("qd[1]", 0.1),
        ("qd[2]", 0.2),
        ("qd[3]", -0.1),
        ("q_ref[1]", 0.1),
        ("q_ref[2]", -0.05),
        ("q_ref[3]", 0.15),
        ("qd_ref[1]", 0.3),
        ("qd_ref[2]", -0.1),
        ("qd_ref[3]", 0.2),
        ("qdd_ref[1]", 0.5),
        ("qdd_ref[2]", -0.4),
        ("qdd_ref[3]", 0.3),
    ];
    let settings = [
        Setting {
            name: "defaults",
            start_time: 0.0,
            parameters: vec![],
            inputs: measured.clone(),
            hold: false,
        },
        Setting {
            name: "measured velocity, external reference",
            start_time: 0.0,
            parameters: vec![("velocity_source", "measured"), ("reference", "external")],
            inputs: measured.clone(),
            hold: false,
        },
        Setting {
            name: "backward differences, external reference, PFTC sigmoid",
            start_time: 0.0,
            parameters: vec![
                ("velocity_source", "backwardDifference"),
                ("reference", "external"),
                ("controller", "PFTC"),
                ("reaching", "sigmoid"),
            ],
            inputs: measured.clone(),
            hold: false,
        },
        // The thresholds move with the measurement only where they widen: the adaptive
        // test widens with the command (so with the measured velocity), the torque test
        // after a start off the differentiator's prior (with M(q)).
        Setting {
            name: "adaptive detection, measured velocity, external reference",
            start_time: 0.0,
            parameters: vec![
                ("detection", "adaptive"),
                ("velocity_source", "measured"),
                ("reference", "external"),
            ],
            inputs: measured.clone(),
            hold: false,
        },
        Setting {
            name: "a read before the new measurement is set",
            start_time: 0.0,
            parameters: vec![],
            inputs: measured.clone(),
            hold: true,
        },
    ];
    let init_knowns = knowns(fmu, &names, true);
    let mut m = Moved::new();
    for setting in &settings {
        at_initialization(fmu, setting, &init_knowns, &mut m);
    }
    let is_input = |k: &str| fmu.info.variables[k].causality == "input";
    let is_flag = |o: &str| o.starts_with("fault_detected");
    // At initialization no sample was measured before: the diagnosis outputs do not
    // yet depend on the other joints' angles (the held-measurement case) nor on the
    // residual's memory; the command depends on every input it declares.
    check(
        "Aftc InitialUnknowns",
        &initial,
        &m,
        &init_knowns,
        |o, k| is_input(k) && o.starts_with("tau"),
    );

    let inputs = knowns(fmu, &names, false);
    let mut m = Moved::new();
    for setting in &settings {
        at_communication_point(fmu, setting, 50, &inputs, &mut m);
    }
    check("Aftc Outputs", &outputs, &m, &inputs, |o, _| !is_flag(o));
    // The command depends on the measurement and the reference.
    let tau = outputs["tau[1]"].as_ref().unwrap();
    for k in ["q[1]", "qd[1]", "q_ref[1]", "qd_ref[1]", "qdd_ref[1]"] {
        assert!(tau.contains(k), "tau[1] on {k}");
    }
}
