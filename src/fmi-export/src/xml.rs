//! What the FMI 2.0 and FMI 3.0 modelDescription.xml share: escaping, numbers as
//! text, the attribute words, the elements written the same way, and the hash that
//! makes the GUID or instantiation token from the document.

use fmi_model::logger::Category;
use fmi_model::variables::{Causality, Initial, Start, VarType, Variability};
use fmi_model::ModelDefinition;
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

/// The opening of a variable's element, the same in FMI 2.0 (`ScalarVariable`) and
/// FMI 3.0 (`Float64`, ...): its name, value reference, description, causality,
/// variability and initial, the tag left open for what the version adds.
#[allow(clippy::too_many_arguments)]
pub fn variable_open(
    w: &mut String,
    element: &str,
    name: &str,
    value_reference: u32,
    description: &str,
    c: Causality,
    v: Variability,
    i: Option<Initial>,
) {
    let _ = write!(
        w,
        r#"    <{element} name="{}" valueReference="{}" description="{}" causality="{}" variability="{}""#,
        escape(name),
        value_reference,
        escape(description),
        causality(c),
        variability(v)
    );
    if let Some(i) = i {
        let _ = write!(w, r#" initial="{}""#, initial(i));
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
