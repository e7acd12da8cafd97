//! modelDescription.xml, generated from the model definition, and its GUID.

use crate::continuous::ModelExchange;
use crate::definition::ModelDefinition;
use crate::logger::Category;
use crate::variables::{Causality, Initial, Start, VarType, Variability};
use std::fmt::Write;

/// Escapes text for an XML attribute value.
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            c => out.push(c),
        }
    }
    out
}

/// A double as xs:double text that parses back to the same value.
pub fn real_text(x: f64) -> String {
    // Rust's shortest round-trip formatting; xs:double accepts "1e-5" and "0.5".
    let s = format!("{x:?}");
    s.replace("inf", "INF")
}

/// A start value as attribute text (FMI 2.0 and 3.0 alike).
pub fn start_text(s: Start) -> String {
    match s {
        Start::Real(x) => real_text(x),
        Start::Integer(x) => x.to_string(),
        Start::Boolean(x) => x.to_string(),
    }
}

/// The attribute values, the same words in FMI 2.0 and FMI 3.0.
pub fn causality(c: Causality) -> &'static str {
    match c {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

pub fn variability(v: Variability) -> &'static str {
    match v {
        Variability::Constant => "constant",
        Variability::Fixed => "fixed",
        Variability::Tunable => "tunable",
        Variability::Discrete => "discrete",
        Variability::Continuous => "continuous",
    }
}

pub fn initial(i: Initial) -> &'static str {
    match i {
        Initial::Exact => "exact",
        Initial::Approx => "approx",
        Initial::Calculated => "calculated",
    }
}

/// The UnitDefinitions element, the same in FMI 2.0 and FMI 3.0.
pub fn unit_definitions(w: &mut String, def: &ModelDefinition) {
    if !def.units.is_empty() {
        let _ = writeln!(w, "  <UnitDefinitions>");
        for u in &def.units {
            let _ = writeln!(w, r#"    <Unit name="{}">"#, escape(u.name));
            let mut base = String::new();
            for (name, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
                if e != 0 {
                    let _ = write!(base, r#" {name}="{e}""#);
                }
            }
            let _ = writeln!(w, "      <BaseUnit{base}/>");
            for (name, factor) in &u.display {
                let _ = writeln!(
                    w,
                    r#"      <DisplayUnit name="{}" factor="{}"/>"#,
                    escape(name),
                    real_text(*factor)
                );
            }
            let _ = writeln!(w, "    </Unit>");
        }
        let _ = writeln!(w, "  </UnitDefinitions>");
    }
}

/// The XML declaration and the root element's attributes up to the date (the
/// caller closes the start tag with its version's own attributes); `token` is the
/// GUID or instantiation token with its attribute name.
pub fn root_start(
    w: &mut String,
    fmi_version: &str,
    def: &ModelDefinition,
    token: (&str, &str),
    generation_tool: &str,
    date_time: Option<&str>,
) {
    let _ = writeln!(w, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = write!(
        w,
        r#"<fmiModelDescription fmiVersion="{fmi_version}" modelName="{}" {}="{}" description="{}" author="{}" version="{}" copyright="{}" license="{}" generationTool="{}""#,
        escape(def.model_name),
        token.0,
        escape(token.1),
        escape(def.description),
        escape(def.author),
        escape(def.version),
        escape(def.copyright),
        escape(def.license),
        escape(generation_tool),
    );
    if let Some(d) = date_time {
        let _ = write!(w, r#" generationDateAndTime="{}""#, escape(d));
    }
}

/// The TypeDefinitions element with the enumeration types: each an `element`
/// (`SimpleType` holding an `Enumeration` in FMI 2.0, `EnumerationType` in FMI 3.0)
/// with its items, values 1, 2, ...
pub fn type_definitions(
    w: &mut String,
    def: &ModelDefinition,
    element: &str,
    wrapper: Option<&str>,
    leading: &str,
) {
    if def.enumerations.is_empty() && leading.is_empty() {
        return;
    }
    let _ = writeln!(w, "  <TypeDefinitions>");
    w.push_str(leading);
    for e in &def.enumerations {
        let _ = writeln!(
            w,
            r#"    <{element} name="{}" description="{}">"#,
            escape(e.name),
            escape(e.description)
        );
        if let Some(x) = wrapper {
            let _ = writeln!(w, "      <{x}>");
        }
        let indent = if wrapper.is_some() {
            "        "
        } else {
            "      "
        };
        for (i, (name, desc)) in e.items.iter().enumerate() {
            let _ = writeln!(
                w,
                r#"{indent}<Item name="{}" value="{}" description="{}"/>"#,
                escape(name),
                i + 1,
                escape(desc)
            );
        }
        if let Some(x) = wrapper {
            let _ = writeln!(w, "      </{x}>");
        }
        let _ = writeln!(w, "    </{element}>");
    }
    let _ = writeln!(w, "  </TypeDefinitions>");
}

/// The LogCategories element, with the descriptions in the version's words.
pub fn log_categories(w: &mut String, description: impl Fn(Category) -> String) {
    let _ = writeln!(w, "  <LogCategories>");
    for c in Category::ALL {
        let _ = writeln!(
            w,
            r#"    <Category name="{}" description="{}"/>"#,
            c.name(),
            escape(&description(c))
        );
    }
    let _ = writeln!(w, "  </LogCategories>");
}

/// The DefaultExperiment element, if the model declares one.
pub fn default_experiment(w: &mut String, def: &ModelDefinition) {
    if let Some((start, stop, step)) = def.default_experiment {
        let _ = writeln!(
            w,
            r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
            real_text(start),
            real_text(stop),
            real_text(step)
        );
    }
}

/// The unit, displayUnit, min and max attributes of a Real (Float64 in FMI 3.0).
pub fn real_attributes(ty: &VarType) -> String {
    let mut attrs = String::new();
    if let VarType::Real {
        unit,
        display_unit,
        min,
        max,
    } = ty
    {
        if let Some(u) = unit {
            let _ = write!(attrs, r#" unit="{}""#, escape(u));
        }
        if let Some(d) = display_unit {
            let _ = write!(attrs, r#" displayUnit="{}""#, escape(d));
        }
        if let Some(m) = min {
            let _ = write!(attrs, r#" min="{}""#, real_text(*m));
        }
        if let Some(m) = max {
            let _ = write!(attrs, r#" max="{}""#, real_text(*m));
        }
    }
    attrs
}

/// ` dependencies="a b" dependenciesKind="dependent dependent"` for the listed
/// indices (FMI 2.0) or value references (FMI 3.0), in the order given.
pub fn dependency_attributes<T: std::fmt::Display>(list: &[T]) -> String {
    let refs: Vec<String> = list.iter().map(T::to_string).collect();
    let kinds = vec!["dependent"; list.len()].join(" ");
    format!(
        r#" dependencies="{}" dependenciesKind="{kinds}""#,
        refs.join(" ")
    )
}

/// The GUID: a 128-bit FNV-1a hash of the model description written with a
/// placeholder GUID and no date, so it changes when, and only when, the
/// interface does.
pub fn guid_of(body: &str) -> String {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    let mut h = OFFSET;
    for b in body.bytes() {
        h ^= b as u128;
        h = h.wrapping_mul(PRIME);
    }
    let x = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[0..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..32]
    )
}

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
        let _ = write!(
            w,
            r#"    <ScalarVariable name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
            escape(&v.name),
            v.value_reference,
            escape(&v.description),
            causality(v.causality),
            variability(v.variability)
        );
        if let Some(i) = v.initial {
            let _ = write!(w, r#" initial="{}""#, initial(i));
        }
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
                   v: &crate::variables::Variable,
                   keep: &dyn Fn(&crate::variables::Variable) -> bool,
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
