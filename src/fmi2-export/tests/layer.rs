//! The generic layer on a toy model, without any robot: description checks, XML,
//! GUID, resource URIs, and the state machine through the Rust API of `Instance`.

use fmi2_export::ffi::file_uri_to_path;
use fmi2_export::instance::{FmuState, Instance, Status};
use fmi2_export::{
    Description, EnumerationType, Logger, Model, ModelDefinition, ModelError, Start, Unit, Values,
    Variable,
};

mod support;

/// x' = u: an integrator with a gain parameter and a mode enumeration.
#[derive(Clone)]
struct Integrator {
    x: f64,
    gain: f64,
}

fn definition(variables: Vec<Variable>) -> ModelDefinition {
    ModelDefinition {
        units: vec![Unit::new("s", [0, 0, 1, 0])],
        enumerations: vec![EnumerationType {
            name: "Mode",
            description: "mode",
            items: vec![("a", "first"), ("b", "second")],
        }],
        ..support::toy_definition("Integrator", variables)
    }
}

fn toy_variables() -> Vec<Variable> {
    vec![
        Variable::real("u", 0)
            .input(Start::Real(0.0))
            .describe("input"),
        Variable::real("x", 1).output(["u"]).describe("state"),
        Variable::real("gain", 2)
            .parameter(Start::Real(1.0))
            .describe("gain")
            .range(Some(0.0), None),
        Variable::enumeration("mode", 0, "Mode")
            .parameter(Start::Integer(1))
            .describe("mode"),
    ]
}

impl Model for Integrator {
    fn definition() -> ModelDefinition {
        definition(toy_variables())
    }
    fn new() -> Self {
        Integrator { x: 0.0, gain: 1.0 }
    }
    fn initialize(&mut self, _t: f64, v: &Values, _log: &Logger) -> Result<(), ModelError> {
        self.gain = v.real(2);
        self.x = 0.0;
        Ok(())
    }
    fn calculate_outputs(
        &mut self,
        _group: usize,
        _t: f64,
        v: &mut Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        v.set_real(1, self.x);
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64, v: &Values, _log: &Logger) -> Result<(), ModelError> {
        self.x += self.gain * v.real(0) * h;
        if self.x.abs() > 1e6 {
            return Err(ModelError::discard("x ran away"));
        }
        Ok(())
    }
    support::x_is_the_state!();
}

fn description() -> &'static Description {
    static D: std::sync::OnceLock<Description> = std::sync::OnceLock::new();
    D.get_or_init(|| Description::new(Integrator::definition()).unwrap())
}

fn instance() -> Instance<Integrator> {
    Instance::new(description(), Logger::silent())
}

/// Why the toy model with `extra` added is refused.
fn refusal(extra: Variable) -> String {
    let mut variables = toy_variables();
    variables.push(extra);
    Description::new(definition(variables)).unwrap_err()
}

#[test]
fn invalid_definitions_are_refused_with_the_culprit_named() {
    let input = |name, vr, text| {
        Variable::real(name, vr)
            .input(Start::Real(0.0))
            .describe(text)
    };
    assert!(refusal(input("u", 9, "again")).contains("u"));
    assert!(refusal(input("y", 1, "same vr as x")).contains("value reference 1"));
    let furlong = Variable::real("z", 5)
        .parameter(Start::Real(0.0))
        .unit("furlong");
    assert!(refusal(furlong.describe("z")).contains("furlong"));
    let on_output = Variable::real("w", 6)
        .output(["x"])
        .describe("depends on an output");
    assert!(refusal(on_output).contains("neither an input nor a parameter"));
    let not_an_item = Variable::enumeration("m2", 3, "Mode").parameter(Start::Integer(7));
    assert!(refusal(not_an_item.describe("bad")).contains("start value"));
    let undescribed = Variable::real("v", 7).input(Start::Real(0.0));
    assert!(refusal(undescribed).contains("description"));
}

#[test]
fn guid_follows_the_interface_only() {
    let a = Description::new(Integrator::definition()).unwrap();
    let b = Description::new(Integrator::definition()).unwrap();
    assert_eq!(a.guid, b.guid);
    let mut other = toy_variables();
    other[2] = Variable::real("gain", 2)
        .parameter(Start::Real(2.0))
        .describe("gain");
    let c = Description::new(definition(other)).unwrap();
    assert_ne!(a.guid, c.guid, "a changed start value changes the GUID");
    assert!(a.xml.contains(&a.guid));
    let dated = a.xml_with_date("2026-01-01T00:00:00Z");
    assert!(dated.contains(r#"generationDateAndTime="2026-01-01T00:00:00Z""#));
    assert_eq!(
        dated.replace(r#" generationDateAndTime="2026-01-01T00:00:00Z""#, ""),
        a.xml
    );
}

#[test]
fn model_structure_lists_outputs_with_their_dependencies() {
    let xml = &description().xml;
    assert!(
        xml.contains(r#"<Unknown index="2" dependencies="1" dependenciesKind="dependent"/>"#),
        "{xml}"
    );
    assert!(xml.contains("<InitialUnknowns>"));
}

#[test]
fn resource_uris_are_decoded() {
    assert_eq!(
        file_uri_to_path("file:///tmp/a%20b/res").unwrap(),
        "/tmp/a b/res"
    );
    assert_eq!(file_uri_to_path("file:/tmp/x").unwrap(), "/tmp/x");
    assert_eq!(
        file_uri_to_path("file://localhost/tmp/x").unwrap(),
        "/tmp/x"
    );
    assert!(file_uri_to_path("http://example/x").is_err());
    assert!(file_uri_to_path("file://server/share").is_err());
    assert!(file_uri_to_path("file:///bad%zz").is_err());
}

#[test]
fn calling_sequence_and_argument_checks() {
    let mut i = instance();
    assert_eq!(i.state(), FmuState::Instantiated);
    assert_eq!(
        i.set_real(&[2], &[-1.0]),
        Status::Error,
        "below min is refused, not clamped"
    );
    let mut i = instance();
    assert_eq!(i.set_real(&[2], &[f64::NAN]), Status::Error);
    let mut i = instance();
    assert_eq!(
        i.set_integer(&[0], &[3]),
        Status::Error,
        "not an enumeration item"
    );
    let mut i = instance();
    assert_eq!(
        i.set_real(&[1], &[1.0]),
        Status::Error,
        "outputs cannot be set"
    );
    let mut i = instance();
    assert_eq!(i.set_real(&[2], &[2.0]), Status::Ok);
    assert_eq!(i.setup_experiment(None, 0.0, Some(1.0)), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    assert_eq!(
        i.set_real(&[2], &[3.0]),
        Status::Error,
        "fixed parameter after init"
    );
    let mut i = instance();
    i.setup_experiment(None, 0.0, Some(1.0));
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert_eq!(i.set_real(&[0], &[1.0]), Status::Ok);
    let mut x = [0.0];
    for k in 0..10 {
        assert_eq!(i.do_step(k as f64 * 0.1, 0.1), Status::Ok);
    }
    assert_eq!(i.get_real(&[1], &mut x), Status::Ok);
    assert!((x[0] - 1.0).abs() < 1e-12);
    assert_eq!(i.do_step(1.0, 0.1), Status::Error, "past stopTime");
    let mut i = instance();
    i.setup_experiment(None, 0.0, None);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    assert_eq!(
        i.do_step(0.5, 0.1),
        Status::Error,
        "not at the current time"
    );
    assert_eq!(i.state(), FmuState::Error);
    assert_eq!(i.reset(), Status::Ok);
    assert_eq!(i.state(), FmuState::Instantiated);
}

#[test]
fn a_discarded_step_leaves_the_time_and_flags_termination() {
    let mut i = instance();
    i.setup_experiment(None, 0.0, None);
    i.enter_initialization_mode();
    i.exit_initialization_mode();
    i.set_real(&[0], &[1e9]);
    assert_eq!(i.do_step(0.0, 0.01), Status::Discard);
    assert_eq!(i.state(), FmuState::StepFailed);
    assert!(i.terminated());
    assert_eq!(i.last_successful_time(), 0.0);
}
