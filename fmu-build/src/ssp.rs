//! The SSP 1.0 archive of the closed loop, `target/fmu/ClosedLoop.ssp`: the committed
//! system structure `ssp/SystemStructure.ssd` at the root and the packaged FMUs under
//! `resources/`. The packager checks the SSD against the model definitions first (every
//! component is one of the project's FMUs, every connector and bound parameter exists
//! with the right causality and type, every connection goes from an output to an input
//! of the same type), so that the archive never ships a wiring the FMUs do not have.
//! ssp/README.md says how Ecos, libcosim and fmpy run it.

use crate::{fmu_dir, workspace_root, BuildError, FmuSpec, SsdError, ValueError, ALL};
use fmi2_export::{Causality, VarType};
// The importer's XML reader, shared with the model-description reader.
use fmi2_host::xml::start_tags;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

/// File name of the archive, next to the FMUs.
pub const SSP_FILE: &str = "ClosedLoop.ssp";

/// The committed system structure.
pub fn ssd_path() -> PathBuf {
    workspace_root().join("ssp").join("SystemStructure.ssd")
}

/// Where [`package`] writes the archive.
pub fn ssp_path() -> PathBuf {
    fmu_dir().join(SSP_FILE)
}

/// One component of the SSD: its FMU and the connectors and parameters it declares.
#[derive(Clone, Debug, Default, PartialEq)]
struct Component {
    source: String,
    /// Connector name, kind, type element (`ssc:Real`, ...).
    connectors: Vec<(String, String, String)>,
    /// Parameter name, type element (`ssv:Real`, ...), value text.
    parameters: Vec<(String, String, String)>,
}

/// What the checks read from the SSD.
#[derive(Clone, Debug, Default, PartialEq)]
struct Ssd {
    version: String,
    components: BTreeMap<String, Component>,
    /// (start element, start connector, end element, end connector).
    connections: Vec<(String, String, String, String)>,
}

fn read_ssd(xml: &str) -> Result<Ssd, SsdError> {
    let tags = start_tags(xml)?;
    let mut ssd = Ssd::default();
    let mut current: Option<String> = None;
    // The connector or parameter whose type element comes next.
    let mut pending_connector: Option<(String, String)> = None;
    let mut pending_parameter: Option<String> = None;
    for tag in &tags {
        let attr = |name: &str| {
            tag.attributes
                .get(name)
                .cloned()
                .ok_or_else(|| SsdError::MissingAttribute {
                    tag: tag.name.clone(),
                    at: tag.at,
                    attribute: name.into(),
                })
        };
        let outside = |parent| SsdError::Outside {
            tag: tag.name.clone(),
            at: tag.at,
            parent,
        };
        let component =
            |current: &Option<String>| current.clone().ok_or_else(|| outside("a component"));
        match tag.name.as_str() {
            "ssd:SystemStructureDescription" => ssd.version = attr("version")?,
            "ssd:Component" => {
                let name = attr("name")?;
                let c = Component {
                    source: attr("source")?,
                    ..Component::default()
                };
                if ssd.components.insert(name.clone(), c).is_some() {
                    return Err(SsdError::TwoComponents(name));
                }
                current = Some(name);
            }
            "ssd:Connector" => {
                component(&current)?;
                pending_connector = Some((attr("name")?, attr("kind")?));
            }
            "ssc:Real" | "ssc:Integer" | "ssc:Boolean" | "ssc:String" | "ssc:Enumeration" => {
                let (name, kind) = pending_connector
                    .take()
                    .ok_or_else(|| outside("a connector"))?;
                let c = component(&current)?;
                ssd.components
                    .get_mut(&c)
                    .expect("current component exists")
                    .connectors
                    .push((name, kind, tag.name.clone()));
            }
            "ssv:Parameter" => {
                component(&current)?;
                pending_parameter = Some(attr("name")?);
            }
            "ssv:Real" | "ssv:Integer" | "ssv:Boolean" | "ssv:String" | "ssv:Enumeration" => {
                let name = pending_parameter
                    .take()
                    .ok_or_else(|| outside("a parameter"))?;
                let c = component(&current)?;
                ssd.components
                    .get_mut(&c)
                    .expect("current component exists")
                    .parameters
                    .push((name, tag.name.clone(), attr("value")?));
            }
            "ssd:Connection" => {
                current = None;
                ssd.connections.push((
                    attr("startElement")?,
                    attr("startConnector")?,
                    attr("endElement")?,
                    attr("endConnector")?,
                ));
            }
            _ => {}
        }
    }
    if let Some((name, _)) = pending_connector {
        return Err(SsdError::UntypedConnector(name));
    }
    if let Some(name) = pending_parameter {
        return Err(SsdError::NoValue(name));
    }
    Ok(ssd)
}

/// The SSD type element a variable's connector must have.
fn connector_type(ty: &VarType) -> &'static str {
    match ty {
        VarType::Real { .. } => "ssc:Real",
        VarType::Integer => "ssc:Integer",
        VarType::Boolean => "ssc:Boolean",
        VarType::Enumeration(_) => "ssc:Enumeration",
    }
}

/// Checks the SSD text against the model definitions of the project's FMUs; returns
/// the FMU of each component by name.
fn check(xml: &str, specs: &[FmuSpec]) -> Result<BTreeMap<String, FmuSpec>, SsdError> {
    let ssd = read_ssd(xml)?;
    if ssd.version != "1.0" {
        return Err(SsdError::Version(ssd.version));
    }
    if ssd.components.is_empty() {
        return Err(SsdError::NoComponent);
    }
    let mut fmus = BTreeMap::new();
    for (name, c) in &ssd.components {
        let spec = specs
            .iter()
            .find(|s| c.source == format!("resources/{}.fmu", s.model_identifier()))
            .ok_or_else(|| SsdError::UnknownSource {
                component: name.clone(),
                file: c.source.clone(),
            })?;
        let d = spec.description();
        let no_variable = |what, variable: &String| SsdError::NoVariable {
            component: name.clone(),
            what,
            name: variable.clone(),
            file: c.source.clone(),
        };
        for (connector, kind, ty) in &c.connectors {
            let v = d
                .by_name(connector)
                .ok_or_else(|| no_variable("", connector))?;
            let want = match v.causality {
                Causality::Input => "input",
                Causality::Output => "output",
                Causality::Parameter => "parameter",
                Causality::CalculatedParameter => "calculatedParameter",
                _ => {
                    return Err(SsdError::NotAConnector {
                        component: name.clone(),
                        connector: connector.clone(),
                        causality: v.causality,
                    })
                }
            };
            if kind != want {
                return Err(SsdError::Kind {
                    component: name.clone(),
                    connector: connector.clone(),
                    kind: kind.clone(),
                    variable: want,
                });
            }
            if ty != connector_type(&v.ty) {
                return Err(SsdError::ConnectorType {
                    component: name.clone(),
                    connector: connector.clone(),
                    element: ty.clone(),
                    variable: connector_type(&v.ty),
                });
            }
        }
        for (parameter, ty, value) in &c.parameters {
            let v = d
                .by_name(parameter)
                .ok_or_else(|| no_variable("parameter ", parameter))?;
            if !matches!(v.causality, Causality::Parameter | Causality::Input) {
                return Err(SsdError::Unbindable {
                    component: name.clone(),
                    parameter: parameter.clone(),
                    causality: v.causality,
                });
            }
            let bad = |why: ValueError| SsdError::BadValue {
                component: name.clone(),
                parameter: parameter.clone(),
                value: value.clone(),
                why,
            };
            match (&v.ty, ty.as_str()) {
                (VarType::Real { .. }, "ssv:Real") => {
                    value
                        .parse::<f64>()
                        .ok()
                        .filter(|x| x.is_finite())
                        .ok_or_else(|| bad(ValueError::NotFinite))?;
                }
                (VarType::Integer, "ssv:Integer") => {
                    value.parse::<i32>().map_err(|e| bad(e.into()))?;
                }
                (VarType::Boolean, "ssv:Boolean") => {
                    value.parse::<bool>().map_err(|e| bad(e.into()))?;
                }
                // SSP 1.0 runners (Ecos, fmpy) set enumerations as integers: bind the
                // item's value with ssv:Integer.
                (VarType::Enumeration(t), "ssv:Integer") => {
                    let x = value.parse::<i32>().map_err(|e| bad(e.into()))?;
                    let e = d.enumeration(t).expect("declared enumeration");
                    if !e.contains(x) {
                        return Err(bad(ValueError::NoItem {
                            enumeration: t.to_string(),
                            value: x,
                        }));
                    }
                }
                (t, other) => {
                    return Err(bad(ValueError::BoundAs {
                        element: other.into(),
                        variable: format!("{t:?}"),
                    }));
                }
            }
        }
        fmus.insert(name.clone(), *spec);
    }
    if ssd.connections.is_empty() {
        return Err(SsdError::NoConnection);
    }
    let mut fed = BTreeMap::new();
    for (se, sc, ee, ec) in &ssd.connections {
        let connection = format!("{se}.{sc} -> {ee}.{ec}");
        let find = |e: &String, c: &String| {
            ssd.components
                .get(e)
                .ok_or_else(|| SsdError::NoElement {
                    connection: connection.clone(),
                    component: e.clone(),
                })?
                .connectors
                .iter()
                .find(|(n, _, _)| n == c)
                .cloned()
                .ok_or_else(|| SsdError::NoConnector {
                    connection: connection.clone(),
                    component: e.clone(),
                    connector: c.clone(),
                })
        };
        let (_, start_kind, start_ty) = find(se, sc)?;
        let (_, end_kind, end_ty) = find(ee, ec)?;
        if start_kind != "output" || end_kind != "input" {
            return Err(SsdError::Direction {
                connection,
                from: start_kind,
                to: end_kind,
            });
        }
        if start_ty != end_ty {
            return Err(SsdError::Types {
                connection,
                from: start_ty,
                to: end_ty,
            });
        }
        if fed.insert((ee.clone(), ec.clone()), ()).is_some() {
            return Err(SsdError::TwoConnections(format!("{ee}.{ec}")));
        }
    }
    for (name, c) in &ssd.components {
        for (connector, kind, _) in &c.connectors {
            if kind == "input" && !fed.contains_key(&(name.clone(), connector.clone())) {
                return Err(SsdError::Unconnected(format!("{name}.{connector}")));
            }
        }
    }
    Ok(fmus)
}

/// Writes `target/fmu/ClosedLoop.ssp` from the committed SSD and the packaged FMUs
/// (`fmus`: the archives [`crate::package`] wrote, found by file name).
pub fn package(fmus: &[PathBuf]) -> Result<PathBuf, BuildError> {
    let source = ssd_path();
    let xml = std::fs::read_to_string(&source).map_err(BuildError::io(&source))?;
    let components = check(&xml, &ALL).map_err(|e| BuildError::Ssd {
        path: source.clone(),
        source: Box::new(e),
    })?;
    let mut resources: Vec<(String, &Path)> = Vec::new();
    for spec in components.values() {
        let file = format!("{}.fmu", spec.model_identifier());
        if resources
            .iter()
            .any(|(n, _)| *n == format!("resources/{file}"))
        {
            continue;
        }
        let path = fmus
            .iter()
            .find(|p| p.file_name().and_then(|n| n.to_str()) == Some(file.as_str()))
            .ok_or_else(|| BuildError::NotPackaged(file.clone()))?;
        resources.push((format!("resources/{file}"), path.as_path()));
    }
    let out = ssp_path();
    std::fs::create_dir_all(fmu_dir()).map_err(BuildError::io(fmu_dir()))?;
    let partial = out.with_extension(format!("ssp.{}.partial", std::process::id()));
    let file = std::fs::File::create(&partial).map_err(BuildError::io(&partial))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    // The FMUs are zip archives already: stored as they are.
    let stored = deflated.compression_method(zip::CompressionMethod::Stored);
    zip.start_file("SystemStructure.ssd", deflated)
        .map_err(BuildError::zip("SystemStructure.ssd"))?;
    zip.write_all(xml.as_bytes())
        .map_err(BuildError::io("SystemStructure.ssd"))?;
    for (name, path) in resources {
        let data = std::fs::read(path).map_err(BuildError::io(path))?;
        zip.start_file(name.as_str(), stored)
            .map_err(BuildError::zip(&name))?;
        zip.write_all(&data).map_err(BuildError::io(&name))?;
    }
    zip.finish().map_err(BuildError::zip(partial.display()))?;
    std::fs::rename(&partial, &out).map_err(BuildError::io(&out))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn committed() -> String {
        std::fs::read_to_string(ssd_path()).expect("ssp/SystemStructure.ssd is committed")
    }

    #[test]
    fn the_committed_ssd_matches_the_fmus() {
        let fmus = check(&committed(), &ALL).unwrap();
        assert_eq!(fmus["plant"].model_identifier(), "Puma560");
        assert_eq!(fmus["controller"].model_identifier(), "Aftc");
    }

    #[test]
    fn the_committed_ssd_wires_the_interface_page_loop() {
        let ssd = read_ssd(&committed()).unwrap();
        let mut wires: Vec<String> = ssd
            .connections
            .iter()
            .map(|(a, b, c, d)| format!("{a}.{b}>{c}.{d}"))
            .collect();
        wires.sort();
        let mut want = Vec::new();
        for i in 1..=3 {
            want.push(format!("plant.q[{i}]>controller.q[{i}]"));
            want.push(format!("plant.qd[{i}]>controller.qd[{i}]"));
            want.push(format!("controller.tau[{i}]>plant.tau[{i}]"));
        }
        want.sort();
        assert_eq!(wires, want);
    }

    #[test]
    fn the_bound_fault_scenario_is_paper1_and_the_arm_starts_on_the_reference() {
        let ssd = read_ssd(&committed()).unwrap();
        let p = &ssd.components["plant"].parameters;
        let d = crate::PUMA560.description();
        let scenario = d.enumeration("FaultScenario").unwrap();
        let value = scenario.value_of("paper1").unwrap().to_string();
        assert!(p.contains(&("fault_scenario".into(), "ssv:Integer".into(), value)));
        let (_, _, qd0) = p.iter().find(|(n, _, _)| n == "qd0[2]").unwrap();
        let omega = std::f64::consts::PI / 5.0;
        assert_eq!(
            qd0.parse::<f64>().unwrap(),
            -omega,
            "qd0[2] = -pi/5 to the last bit"
        );
    }

    #[test]
    fn the_checks_refuse_a_wrong_wiring() {
        let good = committed();
        let cases = [
            (
                r#"endConnector="tau[1]""#,
                r#"endConnector="tau[7]""#,
                "no connector tau[7]",
            ),
            (
                r#"<ssd:Connector name="q[1]" kind="input">"#,
                r#"<ssd:Connector name="q[1]" kind="output">"#,
                "kind output",
            ),
            (
                r#"source="resources/Aftc.fmu""#,
                r#"source="resources/Other.fmu""#,
                "none of resources",
            ),
            (
                r#"<ssv:Integer value="2"/>"#,
                r#"<ssv:Integer value="9"/>"#,
                "no item of FaultScenario",
            ),
            (
                r#"<ssv:Parameter name="qd0[2]">"#,
                r#"<ssv:Parameter name="qd0[4]">"#,
                "no variable",
            ),
            (
                r#"<ssd:Connector name="fault_detected[1]" kind="output"><ssc:Boolean/>"#,
                r#"<ssd:Connector name="fault_detected[1]" kind="output"><ssc:Real/>"#,
                "the variable is ssc:Boolean",
            ),
        ];
        for (from, to, message) in cases {
            assert!(good.contains(from), "{from}");
            let bad = good.replacen(from, to, 1);
            let Err(err) = check(&bad, &ALL) else {
                panic!("{to}: accepted");
            };
            let err = err.to_string();
            assert!(err.contains(message), "{to}: {err}");
        }
    }
}
