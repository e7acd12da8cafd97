//! The FMI 3.0 variants of the FMUs: the same models as the FMI 2.0 ones, exported by
//! `fmi3-export` from their own cdylib crates, packaged to `target/fmu/fmi3/`, with
//! their model descriptions committed under `modelDescription/fmi3/`.

use crate::{date_time_now, docs, fmu_dir, workspace_root, BuildError, FmuSpec};
use fmi2_export::xml::escape;
use fmi3_export::{Fmi3Description, Fmi3Type};
use std::path::{Path, PathBuf};

pub const PUMA560: FmuSpec =
    FmuSpec::with_model_exchange::<fmu_models::Puma560Fmu>("puma560-fmu3", "libpuma560_fmu3.so");

pub const AFTC: FmuSpec =
    FmuSpec::co_simulation::<fmu_models::AftcFmu>("aftc-fmu3", "libaftc_fmu3.so");

pub const ALL: [FmuSpec; 2] = [PUMA560, AFTC];

/// The FMI 3.0 platform tuple of the binaries (FMI 3.0, 2.5.1.1).
pub const PLATFORM: &str = "x86_64-linux";

pub fn description(spec: &FmuSpec) -> Fmi3Description {
    match spec.continuous_states {
        Some(states) => Fmi3Description::with_model_exchange((spec.definition)(), states()),
        None => Fmi3Description::new((spec.definition)()),
    }
    .expect("model definitions are valid")
}

/// Where the FMI 3.0 FMUs go.
pub fn fmu3_dir() -> PathBuf {
    fmu_dir().join("fmi3")
}

pub fn fmu3_path(spec: &FmuSpec) -> PathBuf {
    fmu3_dir().join(format!("{}.fmu", spec.model_identifier()))
}

pub fn committed_description_path(spec: &FmuSpec) -> PathBuf {
    workspace_root()
        .join("modelDescription")
        .join("fmi3")
        .join(format!("{}.xml", spec.model_identifier()))
}

/// Writes `modelDescription/fmi3/<id>.xml` from the definition (no generation date).
pub fn write_committed_description(spec: &FmuSpec) -> Result<PathBuf, BuildError> {
    crate::write_description(committed_description_path(spec), &description(spec).xml)
}

/// Fails when the committed FMI 3.0 model description differs from the code's.
pub fn check_committed_description(spec: &FmuSpec) -> Result<(), BuildError> {
    crate::check_description(committed_description_path(spec), &description(spec).xml)
}

fn type_text(d: &Fmi3Description, ty: Fmi3Type) -> String {
    let _ = d;
    match ty {
        Fmi3Type::Float64 => "Float64".into(),
        Fmi3Type::Int32 => "Int32".into(),
        Fmi3Type::Boolean => "Boolean".into(),
        Fmi3Type::Enumeration(t) => format!("Enumeration {t}"),
    }
}

/// documentation/index.html of an FMI 3.0 FMU: the variables under their FMI 3.0
/// names, each with the FMI 2.0 names of its elements, then the model's own text.
pub fn index_html(d: &Fmi3Description) -> String {
    let def = d.definition();
    let mut rows = String::new();
    for v in &d.variables {
        let s = d.source(v);
        let starts: Vec<String> = v
            .sources
            .iter()
            .map(|&i| docs::start_text(&d.base, &def.variables[i]))
            .filter(|t| !t.is_empty())
            .collect();
        let unit = match &s.ty {
            fmi2_export::VarType::Real { unit, .. } => unit.unwrap_or(""),
            _ => "",
        };
        let fmi2_names: Vec<String> = v
            .sources
            .iter()
            .map(|&i| format!("<code>{}</code>", escape(&def.variables[i].name)))
            .collect();
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{:?}, {:?}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.value_reference,
            s.causality,
            s.variability,
            escape(&type_text(d, v.ty)),
            v.dimension.map_or("scalar".to_string(), |n| format!("[{n}]")),
            escape(unit),
            escape(&starts.join(" ")),
            fmi2_names.join(" "),
            escape(&v.description)
        ));
    }
    let body = format!(
        r#"<h2>FMI 3.0 names</h2>
<p>Every per-joint vector of the FMI 2.0 FMU, the scalars <code>name[1]</code>, <code>name[2]</code>,
<code>name[3]</code>, is one FMI 3.0 array <code>name</code> of three elements (element i is joint i);
<code>fault[i].kind</code>, <code>fault[i].time</code>, <code>fault[i].value</code> and
<code>fault[i].rate</code> are the arrays <code>fault.kind</code>, <code>fault.time</code>,
<code>fault.value</code> and <code>fault.rate</code>. Scalars keep their names; enumerations keep
their items and are read and written with fmi3GetInt64/fmi3SetInt64. Value reference 0 is the
independent variable <code>time</code>.</p>
<p>Where the model text below names FMI 2.0 functions, their FMI 3.0 counterparts behave the same:
fmi3EnterInitializationMode takes fmi2SetupExperiment's arguments; fmi3Error is returned where
fmi2Error is; a discarded step returns fmi3Discard with <code>terminateSimulation = true</code> and
<code>lastSuccessfulTime</code> the time reached (FMI 2.0's fmi2Terminated and
fmi2LastSuccessfulTime statuses). Event Mode is not declared (<code>hasEventMode="false"</code>).</p>
{model_exchange}
<h2>Variables</h2>
<table><tr><th>name</th><th>value reference</th><th>causality, variability</th><th>type</th><th>dimension</th><th>unit</th><th>start</th><th>FMI 2.0 names</th><th>description</th></tr>
{rows}</table>
<h2>Model</h2>
{doc}
"#,
        doc = def.documentation_html,
        model_exchange = model_exchange_html(d),
    );
    let note = format!(
        " The same model code as the FMI 2.0 {}.fmu: the same\ncalls give the same numbers to the bit.",
        escape(def.model_identifier)
    );
    let identity = docs::Identity {
        title: format!("{} (FMI 3.0)", def.model_name),
        standard: "FMI 3.0 Co-Simulation".into(),
        key: ("instantiationToken", &d.instantiation_token),
        separator: "\n",
        note: &note,
    };
    docs::html_page(def, &identity, &body)
}

/// What the documentation says of Model Exchange, when the FMU declares it.
fn model_exchange_html(d: &Fmi3Description) -> String {
    let Some(me) = &d.model_exchange else {
        return "<p>Co-Simulation only.</p>".into();
    };
    let name = |vr: &u32| d.variable(*vr).map_or("?".to_string(), |v| v.name.clone());
    let pairs: Vec<(String, String)> = me
        .pairs
        .iter()
        .map(|(s, der)| (name(s), name(der)))
        .collect();
    docs::model_exchange_html(&pairs, "fmi3UpdateDiscreteStates")
}

/// Packages one FMI 3.0 FMU from its built library: modelDescription.xml,
/// `binaries/x86_64-linux/<id>.so` and `documentation/index.html`.
pub fn package(spec: &FmuSpec) -> Result<PathBuf, BuildError> {
    package_into(spec, &fmu3_dir())
}

pub fn package_into(spec: &FmuSpec, dir: &Path) -> Result<PathBuf, BuildError> {
    let d = description(spec);
    let id = spec.model_identifier();
    let library = crate::library_path(spec);
    let binary = std::fs::read(&library).map_err(BuildError::io(&library))?;
    let xml = d.xml_with_date(&date_time_now());
    let html = index_html(&d);
    crate::write_fmu(
        &dir.join(format!("{id}.fmu")),
        [
            ("modelDescription.xml".into(), xml.as_bytes(), 0o644),
            (format!("binaries/{PLATFORM}/{id}.so"), &binary, 0o755),
            ("documentation/index.html".into(), html.as_bytes(), 0o644),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The names of the interface page's round-2 section.
    #[test]
    fn fmi3_names_follow_the_interface() {
        let p = description(&PUMA560);
        for (name, dim) in [
            ("tau", Some(3)),
            ("q", Some(3)),
            ("qd", Some(3)),
            ("qdd", Some(3)),
            ("tau_actual", Some(3)),
            ("q0", Some(3)),
            ("qd0", Some(3)),
            ("fault.kind", Some(3)),
            ("fault.time", Some(3)),
            ("fault.value", Some(3)),
            ("fault.rate", Some(3)),
            ("uncertainty", None),
            ("fault_scenario", None),
            ("encoder_resolution", None),
            ("max_step", None),
        ] {
            let v = p.by_name(name).unwrap_or_else(|| panic!("Puma560 {name}"));
            assert_eq!(v.dimension, dim, "{name}");
        }
        let a = description(&AFTC);
        for name in [
            "q",
            "qd",
            "q_ref",
            "qd_ref",
            "qdd_ref",
            "tau",
            "residual",
            "fault_estimate",
            "fault_detected",
            "error",
            "sliding",
            "threshold",
            "torque_threshold",
        ] {
            let v = a.by_name(name).unwrap_or_else(|| panic!("Aftc {name}"));
            assert_eq!(v.dimension, Some(3), "{name}");
        }
        assert_eq!(a.by_name("fault_detected").unwrap().ty, Fmi3Type::Boolean);
        assert!(matches!(
            a.by_name("controller").unwrap().ty,
            Fmi3Type::Enumeration("Controller")
        ));
        // No FMI 2.0 element name survives.
        for d in [&p, &a] {
            assert!(d.variables.iter().all(|v| !v.name.contains('[')));
        }
    }
}
