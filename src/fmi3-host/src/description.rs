//! What the FMI 3.0 master reads of modelDescription.xml. It reads the model
//! descriptions this project writes (one variable per line), not arbitrary ones: an
//! importer test of foreign FMUs would need a real XML parser.

use crate::{DescriptionError3, VariableError3};
use std::collections::HashMap;

/// One variable of the model description.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable3 {
    pub name: String,
    pub value_reference: u32,
    /// `Float64`, `Boolean`, `Enumeration`, ...
    pub kind: String,
    pub causality: String,
    /// Elements (1 for a scalar).
    pub len: usize,
    pub declared_type: Option<String>,
    /// The start attribute, split at spaces.
    pub start: Vec<String>,
}

/// What the master reads of modelDescription.xml.
#[derive(Clone, Debug, Default)]
pub struct ModelInfo3 {
    pub model_identifier: String,
    pub instantiation_token: String,
    pub variables: Vec<Variable3>,
    /// Enumeration type -> item name -> value.
    pub enumerations: HashMap<String, HashMap<String, i64>>,
}

fn attribute(line: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let start = line.find(&key)? + key.len();
    let end = start + line[start..].find('"')?;
    Some(
        line[start..end]
            .replace("&lt;", "<")
            .replace("&gt;", ">")
            .replace("&quot;", "\"")
            .replace("&apos;", "'")
            .replace("&amp;", "&"),
    )
}

impl ModelInfo3 {
    pub fn parse(xml: &str) -> Result<Self, DescriptionError3> {
        use DescriptionError3::*;
        let missing = |element: &str, attribute| NoAttribute {
            element: element.to_string(),
            attribute,
        };
        let mut info = ModelInfo3::default();
        let mut enumeration: Option<String> = None;
        let mut in_variables = false;
        for line in xml.lines().map(str::trim) {
            if line.starts_with("<fmiModelDescription") {
                if attribute(line, "fmiVersion").as_deref() != Some("3.0") {
                    return Err(NotFmi3);
                }
                info.instantiation_token = attribute(line, "instantiationToken")
                    .ok_or_else(|| missing("fmiModelDescription", "instantiationToken"))?;
            } else if line.starts_with("<CoSimulation") {
                info.model_identifier = attribute(line, "modelIdentifier")
                    .ok_or_else(|| missing("CoSimulation", "modelIdentifier"))?;
            } else if line.starts_with("<EnumerationType") {
                let name =
                    attribute(line, "name").ok_or_else(|| missing("EnumerationType", "name"))?;
                info.enumerations.insert(name.clone(), HashMap::new());
                enumeration = Some(name);
            } else if line.starts_with("<Item") {
                let t = enumeration.as_ref().ok_or(ItemOutsideType)?;
                let name = attribute(line, "name").ok_or_else(|| missing("Item", "name"))?;
                let value = attribute(line, "value")
                    .and_then(|v| v.parse().ok())
                    .ok_or_else(|| missing("Item", "value"))?;
                info.enumerations
                    .get_mut(t)
                    .expect("inserted")
                    .insert(name, value);
            } else if line.starts_with("<ModelVariables") {
                in_variables = true;
            } else if line.starts_with("</ModelVariables") {
                in_variables = false;
            } else if in_variables && line.starts_with("<Dimension") {
                let n = attribute(line, "start")
                    .and_then(|v| v.parse().ok())
                    .ok_or_else(|| missing("Dimension", "start"))?;
                info.variables.last_mut().ok_or(DimensionFirst)?.len = n;
            } else if in_variables && line.starts_with('<') && !line.starts_with("</") {
                let kind: String = line[1..]
                    .chars()
                    .take_while(|c| c.is_ascii_alphanumeric())
                    .collect();
                let name = attribute(line, "name").ok_or_else(|| missing(&kind, "name"))?;
                info.variables.push(Variable3 {
                    value_reference: attribute(line, "valueReference")
                        .and_then(|v| v.parse().ok())
                        .ok_or_else(|| missing(&name, "valueReference"))?,
                    name,
                    kind,
                    causality: attribute(line, "causality").unwrap_or_else(|| "local".into()),
                    len: 1,
                    declared_type: attribute(line, "declaredType"),
                    start: attribute(line, "start")
                        .map(|s| s.split(' ').map(String::from).collect())
                        .unwrap_or_default(),
                });
            }
        }
        if info.model_identifier.is_empty() {
            return Err(NoElement("CoSimulation"));
        }
        Ok(info)
    }

    pub fn variable(&self, name: &str) -> Result<&Variable3, VariableError3> {
        self.variables
            .iter()
            .find(|v| v.name == name)
            .ok_or_else(|| VariableError3::Unknown(name.to_string()))
    }

    pub fn vr(&self, name: &str) -> Result<u32, VariableError3> {
        Ok(self.variable(name)?.value_reference)
    }
}
