//! The variable declarations of `model_variables!` and `enumeration!`: value
//! references assigned in declaration order, explicit ones kept, structured vectors
//! in index order, typed reads and writes, dependencies named from handles.

use fmi_export::Description;
use fmi_model::{
    vars, Boolean, Causality, Enumeration, ModelDefinition, Real, Start, Store, Values, VarType,
    Variability,
};

fmi_model::enumeration! {
    /// A test enumeration.
    pub enum Mode: "Mode", "how it runs" {
        Slow = "slow", "the first item";
        Fast = "fast", "the second item";
    }
}

fmi_model::model_variables! {
    /// A small model's variables.
    pub struct TestVariables {
        u[2]: Real = input(1.5).unit("s").describe("input {i}"),
        y[2]: Real = output(0).depends_on(|i| vars![V.u[i - 1], V.gain]).describe("output {i}"),
        flag: Boolean = output(0).depends_on(|_| vars![]).describe("a flag"),
        mode: Mode = parameter(Mode::Fast).describe("the mode"),
        late @ 40: Real = parameter(2.0).tunable().min(0.0).describe("a published reference"),
        part[2]: Part {
            on: Boolean = parameter(false).tunable().describe("part {i} on"),
            level: Real = parameter_each(&[3.0, 4.0]).describe("level of part {i}"),
        },
        gain: Real = parameter(0.5).describe("a gain"),
    }
}

const V: TestVariables = TestVariables::HANDLES;

fn definition() -> ModelDefinition {
    let (variables, enumerations) = TestVariables::declarations();
    ModelDefinition {
        model_identifier: "Test",
        model_name: "Test",
        description: "test",
        author: "",
        version: "0",
        copyright: "",
        license: "",
        default_experiment: None,
        units: vec![fmi_model::Unit::new("s", [0, 0, 1, 0])],
        enumerations,
        variables,
        documentation_html: String::new(),
    }
}

#[test]
fn value_references_follow_the_declaration_order_per_store() {
    let vr = |h: fmi_model::AnyVar| (h.store, h.vr);
    assert_eq!(vr(V.u[0].any()), (Store::Real, 0));
    assert_eq!(vr(V.u[1].any()), (Store::Real, 1));
    assert_eq!(vr(V.y[1].any()), (Store::Real, 3));
    assert_eq!(vr(V.flag.any()), (Store::Boolean, 0));
    assert_eq!(vr(V.mode.any()), (Store::Integer, 0));
    // Kept as declared, without moving the count: the next Real gets 4.
    assert_eq!(vr(V.late.any()), (Store::Real, 40));
    // A structured vector: each field's elements consecutive, field after field.
    assert_eq!(vr(V.part[0].on.any()), (Store::Boolean, 1));
    assert_eq!(vr(V.part[1].on.any()), (Store::Boolean, 2));
    assert_eq!(vr(V.part[0].level.any()), (Store::Real, 4));
    assert_eq!(vr(V.part[1].level.any()), (Store::Real, 5));
    assert_eq!(vr(V.gain.any()), (Store::Real, 6));
}

#[test]
fn the_table_has_the_declared_names_attributes_and_order() {
    let d = Description::new(definition()).expect("valid definition");
    let names: Vec<&str> = d
        .definition
        .variables
        .iter()
        .map(|v| v.name.as_str())
        .collect();
    assert_eq!(
        names,
        [
            "u[1]",
            "u[2]",
            "y[1]",
            "y[2]",
            "flag",
            "mode",
            "late",
            "part[1].on",
            "part[1].level",
            "part[2].on",
            "part[2].level",
            "gain"
        ]
    );
    let u2 = d.by_name("u[2]").unwrap();
    assert_eq!(u2.description, "input 2");
    assert_eq!(u2.causality, Causality::Input);
    assert_eq!(u2.start, Some(Start::Real(1.5)));
    assert!(matches!(
        u2.ty,
        VarType::Real {
            unit: Some("s"),
            ..
        }
    ));
    let y2 = d.by_name("y[2]").unwrap();
    assert_eq!(
        y2.dependencies.as_deref(),
        Some(&["u[2]".to_string(), "gain".to_string()][..])
    );
    assert_eq!(d.by_name("flag").unwrap().dependencies, Some(vec![]));
    let mode = d.by_name("mode").unwrap();
    assert_eq!(mode.start, Some(Start::Integer(2)));
    assert_eq!(mode.variability, Variability::Fixed);
    let late = d.by_name("late").unwrap();
    assert_eq!(late.variability, Variability::Tunable);
    assert_eq!(late.ty.bounds(), (0.0, f64::INFINITY));
    assert_eq!(
        d.by_name("part[2].level").unwrap().start,
        Some(Start::Real(4.0))
    );
    assert_eq!(
        d.by_name("part[1].on").unwrap().variability,
        Variability::Tunable
    );
    assert_eq!(d.definition.enumerations, vec![Mode::enumeration_type()]);
    assert_eq!(
        TestVariables::name_of(V.part[1].level.any()),
        "part[2].level"
    );
}

#[test]
fn handles_read_and_write_the_values_of_their_type() {
    let d = Description::new(definition()).unwrap();
    let mut values: Values = d.start_values.clone();
    assert_eq!(values.get(V.u), [1.5, 1.5]);
    assert_eq!(values.get(V.part[1].level), 4.0);
    assert_eq!(values.item(V.mode), Ok(Mode::Fast));
    values.set(V.y, [1.0, 2.0]);
    values.set(V.flag, true);
    assert_eq!(values.get(V.y), [1.0, 2.0]);
    assert!(values.get(V.flag));
    // A value that is not an item (the layer refuses such sets) is an error, not a panic.
    values.integers[V.mode.value_reference() as usize] = 3;
    let e = values.item(V.mode).unwrap_err();
    assert_eq!(e.to_string(), "3 is not an item of Mode");
}

#[test]
fn enumerations_give_their_fmi_items() {
    assert_eq!(Mode::Slow.value(), 1);
    assert_eq!(Mode::Fast.value(), 2);
    assert_eq!(Mode::from_value(2), Some(Mode::Fast));
    assert_eq!(Mode::from_value(0), None);
    assert_eq!(Mode::from_value(3), None);
    assert_eq!(Mode::Fast.fmi_name(), "fast");
    let t = Mode::enumeration_type();
    assert_eq!(t.name, "Mode");
    assert_eq!(
        t.items,
        vec![("slow", "the first item"), ("fast", "the second item")]
    );
}
