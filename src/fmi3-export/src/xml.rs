//! modelDescription.xml of FMI 3.0, written from the same model definition as the
//! FMI 2.0 one.

use crate::description::{Fmi3Description, Fmi3Type, TIME_VALUE_REFERENCE};
use fmi_export::xml::{
    default_experiment, dependency_attributes, escape, guid_of, log_categories, real_text,
    root_start, start_text, type_definitions, unit_definitions, variable_open,
};
use fmi_model::{Category, Causality, ModelDefinition, VarType};
use std::fmt::Write;

/// A description is complete with its document: its constructors are here, where the
/// document is written.
impl Fmi3Description {
    /// Checks the definition as FMI 2.0 does, then groups the elements of every vector
    /// `name[1..n]` into one array. A group whose elements differ in anything but their
    /// start value, description and dependencies (type, unit, range, causality,
    /// variability, initial), or whose indices are not 1..n, is refused.
    pub fn new(definition: ModelDefinition) -> Result<Self, String> {
        Self::build(definition, None).map(Self::with_document)
    }

    /// [`Fmi3Description::new`] for a model also exported for Model Exchange, with its
    /// continuous states as (state, derivative) FMI 2.0 names in state-vector order
    /// ([`fmi_model::ContinuousModel::continuous_states`]). The states must form whole
    /// FMI 3.0 arrays, each with one array of derivatives.
    pub fn with_model_exchange(
        definition: ModelDefinition,
        states: Vec<(String, String)>,
    ) -> Result<Self, String> {
        Self::build(definition, Some(states)).map(Self::with_document)
    }

    /// The instantiation token hashes the document written with a placeholder token
    /// and no date.
    fn with_document(mut d: Fmi3Description) -> Fmi3Description {
        let body = model_description(&d, "TOKEN", None);
        d.instantiation_token = guid_of(&body);
        d.xml = model_description(&d, &d.instantiation_token, None);
        d
    }

    /// The modelDescription.xml with a generation date (xs:dateTime).
    pub fn xml_with_date(&self, date_time: &str) -> String {
        model_description(self, &self.instantiation_token, Some(date_time))
    }
}

/// The log category descriptions, in FMI 3.0's status names.
pub fn category_description(c: Category) -> String {
    c.description().replace("fmi2", "fmi3")
}

/// Writes the FMI 3.0 modelDescription.xml.
pub fn model_description(d: &Fmi3Description, token: &str, date_time: Option<&str>) -> String {
    let def = d.definition();
    let mut x = String::with_capacity(64 * 1024);
    let w = &mut x;
    root_start(
        w,
        "3.0",
        def,
        ("instantiationToken", token),
        concat!("fmi3-export ", env!("CARGO_PKG_VERSION")),
        date_time,
    );
    let _ = writeln!(w, r#" variableNamingConvention="structured">"#);
    if d.model_exchange.is_some() {
        let _ = writeln!(
            w,
            r#"  <ModelExchange modelIdentifier="{}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" needsCompletedIntegratorStep="false" providesEvaluateDiscreteStates="false"/>"#,
            escape(def.model_identifier)
        );
    }
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#,
        escape(def.model_identifier)
    );

    unit_definitions(w, def);

    let float_types = float64_types(d);
    let mut leading = String::new();
    for (unit, display) in &float_types {
        let _ = write!(
            leading,
            r#"    <Float64Type name="{}" unit="{}""#,
            escape(&float64_type_name(unit, *display)),
            escape(unit)
        );
        if let Some(display) = display {
            let _ = write!(leading, r#" displayUnit="{}""#, escape(display));
        }
        let _ = writeln!(leading, "/>");
    }
    type_definitions(w, def, "EnumerationType", None, &leading);

    log_categories(w, category_description);
    default_experiment(w, def);

    let _ = writeln!(w, "  <ModelVariables>");
    let _ = writeln!(
        w,
        r#"    <Float64 name="time" valueReference="{TIME_VALUE_REFERENCE}" causality="independent" variability="continuous" declaredType="s" description="simulation time"/>"#
    );
    for v in &d.variables {
        let s = d.source(v);
        let element = match v.ty {
            Fmi3Type::Float64 => "Float64",
            Fmi3Type::Int32 => "Int32",
            Fmi3Type::Boolean => "Boolean",
            Fmi3Type::Enumeration(_) => "Enumeration",
        };
        variable_open(
            w,
            element,
            &v.name,
            v.value_reference,
            &v.description,
            s.causality,
            s.variability,
            s.initial,
        );
        match &s.ty {
            VarType::Real {
                unit,
                display_unit,
                min,
                max,
            } => {
                if let Some(u) = unit {
                    let name = float64_type_name(u, *display_unit);
                    let _ = write!(w, r#" declaredType="{}""#, escape(&name));
                }
                if let Some(m) = min {
                    let _ = write!(w, r#" min="{}""#, real_text(*m));
                }
                if let Some(m) = max {
                    let _ = write!(w, r#" max="{}""#, real_text(*m));
                }
            }
            VarType::Enumeration(t) => {
                let _ = write!(w, r#" declaredType="{}""#, escape(t));
            }
            VarType::Integer | VarType::Boolean => {}
        }
        if let Some(state) = v.derivative_of {
            let _ = write!(w, r#" derivative="{state}""#);
        }
        let starts = d.starts(v);
        if !starts.is_empty() {
            let list: Vec<String> = starts.into_iter().map(start_text).collect();
            let _ = write!(w, r#" start="{}""#, list.join(" "));
        }
        match v.dimension {
            Some(n) => {
                let _ = writeln!(w, ">");
                let _ = writeln!(w, r#"      <Dimension start="{n}"/>"#);
                let _ = writeln!(w, "    </{element}>");
            }
            None => {
                let _ = writeln!(w, "/>");
            }
        }
    }
    let _ = writeln!(w, "  </ModelVariables>");

    let _ = writeln!(w, "  <ModelStructure>");
    // With Model Exchange the continuous states are knowns too: every output and
    // derivative is declared to depend on them (a superset of the true dependencies,
    // which is allowed; the inputs stay as the model declares them).
    let states: Vec<u32> = d
        .model_exchange
        .as_ref()
        .map(|me| me.pairs.iter().map(|(s, _)| *s).collect())
        .unwrap_or_default();
    // One list of dependencies per variable (the model's declarations, mapped onto
    // the arrays) gives both lists, as in FMI 2.0: at communication points and events
    // an output depends on the inputs among them (and the states), at initialization
    // on the knowns among them: inputs and the variables with initial exact.
    let input = |vr: &u32| {
        d.variable(*vr)
            .is_some_and(|v| d.source(v).causality == Causality::Input)
    };
    let known_at_init = |vr: &u32| {
        d.variable(*vr)
            .is_some_and(|v| d.source(v).is_known_at_initialization())
    };
    let dependencies =
        |deps: &Option<Vec<u32>>, keep: &dyn Fn(&u32) -> bool, states: &[u32]| match deps {
            Some(declared) => {
                let mut list: Vec<u32> = declared.iter().copied().filter(|vr| keep(vr)).collect();
                list.extend(
                    states
                        .iter()
                        .filter(|s| !list.contains(s))
                        .collect::<Vec<_>>(),
                );
                list.sort_unstable();
                dependency_attributes(&list)
            }
            None => String::new(),
        };
    for v in d.outputs() {
        let _ = writeln!(
            w,
            r#"    <Output valueReference="{}"{}/>"#,
            v.value_reference,
            dependencies(&v.dependencies, &input, &states)
        );
    }
    if let Some(me) = &d.model_exchange {
        for (_, derivative) in &me.pairs {
            let v = d.variable(*derivative).expect("a variable");
            let _ = writeln!(
                w,
                r#"    <ContinuousStateDerivative valueReference="{derivative}"{}/>"#,
                dependencies(&v.dependencies, &input, &states)
            );
        }
    }
    for v in d.initial_unknowns() {
        let _ = writeln!(
            w,
            r#"    <InitialUnknown valueReference="{}"{}/>"#,
            v.value_reference,
            dependencies(&v.dependencies, &known_at_init, &[])
        );
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}

/// The Float64 types of the description: one per unit and display unit the variables
/// use (and `s` for time), in order of first use. Variables name their unit through
/// `declaredType`, as the standard's Reference-FMUs do, rather than by a `unit`
/// attribute of their own: the standard allows both, but not every FMI 3.0 reader
/// knows the second (the `fmi` crate's schema refuses it).
fn float64_types(d: &Fmi3Description) -> Vec<(&'static str, Option<&'static str>)> {
    let mut types: Vec<(&'static str, Option<&'static str>)> = vec![("s", None)];
    for v in &d.variables {
        if let VarType::Real {
            unit: Some(u),
            display_unit,
            ..
        } = d.source(v).ty
        {
            if !types.contains(&(u, display_unit)) {
                types.push((u, display_unit));
            }
        }
    }
    types
}

/// The name of the Float64 type of a unit: the unit itself, or "unit (display unit)".
fn float64_type_name(unit: &str, display: Option<&str>) -> String {
    match display {
        Some(d) => format!("{unit} ({d})"),
        None => unit.to_string(),
    }
}
