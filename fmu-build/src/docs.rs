//! Documentation generated from the model definitions: the FMU's
//! `documentation/index.html` and the README's parameter tables.

use crate::BuildError;
use fmi2_export::xml::{escape, real_text};
use fmi2_export::{Causality, Description, ModelDefinition, Start, VarType, Variable};

fn causality(v: &Variable) -> &'static str {
    match v.causality {
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculated parameter",
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Local => "local",
        Causality::Independent => "independent",
    }
}

fn type_name(v: &Variable) -> String {
    match &v.ty {
        VarType::Real { .. } => "Real".into(),
        VarType::Integer => "Integer".into(),
        VarType::Boolean => "Boolean".into(),
        VarType::Enumeration(t) => format!("Enumeration {t}"),
    }
}

fn unit(v: &Variable) -> &'static str {
    match &v.ty {
        VarType::Real { unit, .. } => unit.unwrap_or(""),
        _ => "",
    }
}

/// The start value as a user writes it (enumeration items by name).
pub fn start_text(d: &fmi2_export::fmi_export::Description, v: &Variable) -> String {
    match (&v.ty, v.start) {
        (VarType::Enumeration(t), Some(Start::Integer(x))) => d
            .enumeration(t)
            .and_then(|e| e.items.get((x - 1) as usize))
            .map(|(n, _)| n.to_string())
            .unwrap_or_else(|| x.to_string()),
        (_, Some(Start::Real(x))) => real_text(x),
        (_, Some(Start::Integer(x))) => x.to_string(),
        (_, Some(Start::Boolean(x))) => x.to_string(),
        (_, None) => String::new(),
    }
}

/// documentation/index.html of an FMU.
pub fn index_html(d: &Description) -> String {
    let def = &d.definition;
    let mut rows = String::new();
    for v in &def.variables {
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            causality(v),
            escape(&type_name(v)),
            escape(unit(v)),
            escape(&start_text(d, v)),
            v.value_reference,
            escape(&v.description)
        ));
    }
    let mut enums = String::new();
    for e in &def.enumerations {
        enums.push_str(&format!(
            "<h3>{}</h3><p>{}</p><ol>\n",
            escape(e.name),
            escape(e.description)
        ));
        for (name, desc) in &e.items {
            enums.push_str(&format!(
                "<li><code>{}</code>: {}</li>\n",
                escape(name),
                escape(desc)
            ));
        }
        enums.push_str("</ol>\n");
    }
    let interfaces = if d.model_exchange.is_some() {
        "Model Exchange and Co-Simulation"
    } else {
        "Co-Simulation"
    };
    let body = format!(
        r#"{model_exchange}
<h2>Model</h2>
{doc}
<h2>Variables</h2>
<table><tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>start</th><th>value reference</th><th>description</th></tr>
{rows}</table>
<h2>Enumerations</h2>
{enums}
"#,
        doc = def.documentation_html,
        model_exchange = match &d.model_exchange {
            Some(me) => {
                let name = |vr: &u32| {
                    d.variable(fmi2_export::Store::Real, *vr)
                        .map_or("?".to_string(), |v| v.name.clone())
                };
                let pairs: Vec<(String, String)> = me
                    .states
                    .iter()
                    .zip(&me.derivatives)
                    .map(|(s, der)| (name(s), name(der)))
                    .collect();
                model_exchange_html(&pairs, "fmi2NewDiscreteStates")
            }
            None => String::new(),
        },
    );
    let identity = Identity {
        title: def.model_name.to_string(),
        standard: format!("FMI 2.0 {interfaces}"),
        key: ("GUID", &d.guid),
        separator: " ",
        note: "",
    };
    html_page(def, &identity, &body)
}

/// What the head of an FMU's documentation says of it, in either FMI version.
pub struct Identity<'a> {
    /// The page's title and heading (plain text).
    pub title: String,
    /// The standard and interfaces, e.g. `FMI 2.0 Co-Simulation`.
    pub standard: String,
    /// The identifying attribute of the description and its value (the GUID, the
    /// instantiation token).
    pub key: (&'a str, &'a str),
    /// Between that value and the version (a space or a line break).
    pub separator: &'a str,
    /// HTML after the license, in the same paragraph.
    pub note: &'a str,
}

/// An FMU's documentation/index.html: the head, the heading, the model's description
/// and `identity`, then `body` (HTML, ending with a line break).
pub fn html_page(def: &ModelDefinition, identity: &Identity, body: &str) -> String {
    let (key, value) = identity.key;
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:2px 6px;text-align:left}}</style>
</head><body>
<h1>{title}</h1>
<p>{description}</p>
<p>{standard}, modelIdentifier <code>{id}</code>, {key} <code>{value}</code>,{separator}version {version}, license {license}.{note}</p>
{body}</body></html>
"#,
        title = escape(&identity.title),
        description = escape(def.description),
        standard = identity.standard,
        id = escape(def.model_identifier),
        value = escape(value),
        separator = identity.separator,
        version = escape(def.version),
        license = escape(def.license),
        note = identity.note,
    )
}

/// What the documentation says of the plant's Model Exchange, in both FMI versions:
/// the (state, derivative) names and the function that announces time events.
pub fn model_exchange_html(pairs: &[(String, String)], announces: &str) -> String {
    let states: Vec<String> = pairs
        .iter()
        .map(|(s, der)| {
            format!(
                "<code>{}</code> (derivative <code>{}</code>)",
                escape(s),
                escape(der)
            )
        })
        .collect();
    format!(
        r#"<h2>Model Exchange</h2>
<p>The same archive and binary also declare Model Exchange (same modelIdentifier): the
importer's solver integrates the continuous states {states}; the derivatives are the model's
own outputs, the numbers its Co-Simulation RK4 integrates. Event indicators: none. The
right-hand side is smooth in the velocities (the friction (49) is viscous plus position terms
and the disturbance (50) is sin q', so there is no Coulomb sign change to locate); the fault
onsets, where the actuator torque jumps, are time events announced by {announces} as
nextEventTime. The encoder quantization is Co-Simulation only: in Model Exchange q is the
continuous state, and <code>encoder_resolution</code> &gt; 0 is refused when initialization
ends; <code>max_step</code> is not used.</p>"#,
        states = states.join(", "),
    )
}

/// A Markdown table of the parameters (for the README).
pub fn parameter_table(d: &Description) -> String {
    let mut out = String::from(
        "| parameter | type | variability | unit | default | meaning |\n|---|---|---|---|---|---|\n",
    );
    for v in d
        .definition
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let variability = if v.is_tunable_parameter() {
            "**tunable**"
        } else {
            "fixed"
        };
        out.push_str(&format!(
            "| `{}` | {} | {variability} | {} | {} | {} |\n",
            v.name,
            type_name(v),
            unit(v),
            start_text(d, v),
            v.description.replace('|', "\\|")
        ));
    }
    out
}

const README_BEGIN: &str =
    "<!-- BEGIN generated: Aftc parameters (cargo run -p fmu-build -- --write-readme) -->";
const README_END: &str = "<!-- END generated: Aftc parameters -->";

/// The README with its generated parameter table replaced by the current one.
pub fn readme_with_parameters(readme: &str, aftc: &Description) -> Result<String, BuildError> {
    let start = readme.find(README_BEGIN).ok_or(BuildError::ReadmeMarker(
        "generated parameter section marker",
    ))?;
    let end = readme.find(README_END).ok_or(BuildError::ReadmeMarker(
        "end marker of the parameter section",
    ))?;
    Ok(format!(
        "{}{README_BEGIN}\n{}{}",
        &readme[..start],
        parameter_table(aftc),
        &readme[end..]
    ))
}
