//! modelDescription.xml of FMI 2.0, written from the model definition (the parts
//! both versions write alike are `fmi_export::xml`'s, re-exported here).

pub use fmi_export::xml::*;
use fmi_export::ModelExchange;
use fmi_model::{Causality, Initial, ModelDefinition, VarType, Variable};
use std::fmt::Write;

/// Writes modelDescription.xml of a Co-Simulation FMU.
pub fn model_description(def: &ModelDefinition, guid: &str, date_time: Option<&str>) -> String {
    model_description_of(def, None, guid, date_time)
}

/// Writes modelDescription.xml, with the Model Exchange interface when `me` is given:
/// its element, the `derivative` attribute of each state's derivative, and the
/// Derivatives of the model structure. The continuous states are then knowns of the
/// outputs and derivatives too: each is declared to depend on all of them (a superset
/// of the true dependencies, which the standard allows; as the FMI 3.0 description).
pub fn model_description_of(
    def: &ModelDefinition,
    me: Option<&ModelExchange>,
    guid: &str,
    date_time: Option<&str>,
) -> String {
    // 1-based index of the variable with Real value reference vr.
    let index_of_real = |vr: u32| {
        def.variables
            .iter()
            .position(|v| matches!(v.ty, VarType::Real { .. }) && v.value_reference == vr)
            .map(|i| i + 1)
            .expect("continuous states are Reals of the definition")
    };
    let state_indices: Vec<usize> = me
        .map(|me| me.states.iter().map(|&vr| index_of_real(vr)).collect())
        .unwrap_or_default();
    let mut x = String::with_capacity(64 * 1024);
    let w = &mut x;
    root_start(
        w,
        "2.0",
        def,
        ("guid", guid),
        concat!("fmi2-export ", env!("CARGO_PKG_VERSION")),
        date_time,
    );
    let _ = writeln!(
        w,
        r#" variableNamingConvention="structured" numberOfEventIndicators="0">"#
    );
    if me.is_some() {
        let _ = writeln!(
            w,
            r#"  <ModelExchange modelIdentifier="{}" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
            escape(def.model_identifier)
        );
    }
    let _ = writeln!(
        w,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#,
        escape(def.model_identifier)
    );

    unit_definitions(w, def);

    type_definitions(w, def, "SimpleType", Some("Enumeration"), "");
    log_categories(w, |c| c.description().to_string());
    default_experiment(w, def);

    let _ = writeln!(w, "  <ModelVariables>");
    for (i, v) in def.variables.iter().enumerate() {
        let _ = writeln!(w, "    <!-- index {} -->", i + 1);
        variable_open(
            w,
            "ScalarVariable",
            &v.name,
            v.value_reference,
            &v.description,
            v.causality,
            v.variability,
            v.initial,
        );
        let _ = writeln!(w, ">");
        let start = match v.start {
            Some(s) => format!(r#" start="{}""#, start_text(s)),
            None => String::new(),
        };
        match &v.ty {
            VarType::Real { .. } => {
                let mut attrs = real_attributes(&v.ty);
                if let Some(state) = me.and_then(|me| me.state_of_derivative(v.value_reference)) {
                    let _ = write!(attrs, r#" derivative="{}""#, index_of_real(state));
                }
                let _ = writeln!(w, "      <Real{attrs}{start}/>");
            }
            VarType::Integer => {
                let _ = writeln!(w, "      <Integer{start}/>");
            }
            VarType::Boolean => {
                let _ = writeln!(w, "      <Boolean{start}/>");
            }
            VarType::Enumeration(t) => {
                let _ = writeln!(
                    w,
                    r#"      <Enumeration declaredType="{}"{start}/>"#,
                    escape(t)
                );
            }
        }
        let _ = writeln!(w, "    </ScalarVariable>");
    }
    let _ = writeln!(w, "  </ModelVariables>");

    let _ = writeln!(w, "  <ModelStructure>");
    // One list of dependencies per output (the variables' declarations) gives both
    // lists: at communication points an output depends on inputs only (parameters
    // cannot change there, or are knowns of neither list), at initialization on the
    // inputs and the variables with initial exact (FMI 2.0, 2.2.8). Indices ascend.
    let unknown = |w: &mut String,
                   i: usize,
                   v: &Variable,
                   keep: &dyn Fn(&Variable) -> bool,
                   states: &[usize]| {
        match &v.dependencies {
            Some(deps) => {
                let mut list: Vec<usize> = def
                    .variables
                    .iter()
                    .enumerate()
                    .filter(|(_, x)| keep(x) && deps.contains(&x.name))
                    .map(|(k, _)| k + 1)
                    .collect();
                for &s in states {
                    if !list.contains(&s) {
                        list.push(s);
                    }
                }
                list.sort_unstable();
                let _ = writeln!(
                    w,
                    r#"      <Unknown index="{}"{}/>"#,
                    i + 1,
                    dependency_attributes(&list)
                );
            }
            None => {
                let _ = writeln!(w, r#"      <Unknown index="{}"/>"#, i + 1);
            }
        }
    };
    let outputs: Vec<_> = def
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .collect();
    if !outputs.is_empty() {
        let _ = writeln!(w, "    <Outputs>");
        for (i, v) in &outputs {
            unknown(
                w,
                *i,
                v,
                &|x| x.causality == Causality::Input,
                &state_indices,
            );
        }
        let _ = writeln!(w, "    </Outputs>");
    }
    if let Some(me) = me {
        let _ = writeln!(w, "    <Derivatives>");
        for &vr in &me.derivatives {
            let i = index_of_real(vr) - 1;
            unknown(
                w,
                i,
                &def.variables[i],
                &|x| x.causality == Causality::Input,
                &state_indices,
            );
        }
        let _ = writeln!(w, "    </Derivatives>");
    }
    // InitialUnknowns: outputs with initial approx or calculated, and calculated
    // parameters (FMI 2.0, 2.2.8), in index order.
    let initial_unknowns: Vec<_> = def
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            (v.causality == Causality::Output
                && matches!(v.initial, Some(Initial::Approx) | Some(Initial::Calculated)))
                || v.causality == Causality::CalculatedParameter
        })
        .collect();
    if !initial_unknowns.is_empty() {
        let _ = writeln!(w, "    <InitialUnknowns>");
        for (i, v) in initial_unknowns {
            unknown(w, i, v, &|x| x.is_known_at_initialization(), &[]);
        }
        let _ = writeln!(w, "    </InitialUnknowns>");
    }
    let _ = writeln!(w, "  </ModelStructure>");
    let _ = writeln!(w, "</fmiModelDescription>");
    x
}
