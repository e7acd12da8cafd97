//! The model-description reader on the committed model descriptions of both FMUs and
//! on documents it must refuse.

use fmi2_host::xml::XmlError;
use fmi2_host::{DescriptionError, Kind, ModelInfo};
use std::path::Path;

fn committed(id: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../modelDescription")
        .join(format!("{id}.xml"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn reads_every_variable_and_enumeration_of_both_fmus() {
    for id in ["Puma560", "Aftc"] {
        let xml = committed(id);
        let info = ModelInfo::parse(&xml).unwrap();
        assert_eq!(info.model_identifier, id);
        let guid = xml
            .split("guid=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap();
        assert_eq!(info.guid, guid);
        assert_eq!(info.variables.len(), xml.matches("<ScalarVariable").count());
        assert_eq!(info.enumerations.len(), xml.matches("<SimpleType").count());
        for (name, v) in &info.variables {
            let tag = format!(
                "<ScalarVariable name=\"{name}\" valueReference=\"{}\"",
                v.value_reference
            );
            assert!(xml.contains(&tag), "{id}: {name} vr {}", v.value_reference);
        }
    }
    let aftc = ModelInfo::parse(&committed("Aftc")).unwrap();
    let controller = aftc.variable("controller").unwrap();
    assert_eq!(controller.kind, Kind::Enumeration);
    assert_eq!(controller.causality, "parameter");
    assert_eq!(controller.declared_type.as_deref(), Some("Controller"));
    assert_eq!(aftc.enum_value("controller", "CTC"), Ok(1));
    assert_eq!(aftc.enum_value("controller", "AFTC"), Ok(3));
    assert!(aftc.enum_value("controller", "LQR").is_err());
    assert_eq!(aftc.variable("Kp").unwrap().kind, Kind::Real);
    let puma = ModelInfo::parse(&committed("Puma560")).unwrap();
    assert_eq!(puma.variable("q[1]").unwrap().causality, "output");
    assert_eq!(puma.vr3("tau").unwrap().len(), 3);
}

#[test]
fn refuses_what_it_cannot_read() {
    let cs = "<CoSimulation modelIdentifier=\"M\"/>";
    let missing = |element, attribute| DescriptionError::NoAttribute { element, attribute };
    for (xml, expected) in [
        ("<a/>", DescriptionError::NoElement("fmiModelDescription")),
        ("<fmiModelDescription/>", missing("fmiModelDescription", "guid")),
        ("<fmiModelDescription guid=\"g\"/>", DescriptionError::NoElement("CoSimulation")),
        (
            &format!("<fmiModelDescription guid=\"g\">{cs}<ScalarVariable name=\"s\" valueReference=\"0\"><String/></ScalarVariable></fmiModelDescription>"),
            DescriptionError::UnsupportedType("s".into()),
        ),
        (
            &format!("<fmiModelDescription guid=\"g\">{cs}<ScalarVariable name=\"s\"><Real/></ScalarVariable></fmiModelDescription>"),
            missing("ScalarVariable", "valueReference"),
        ),
    ] {
        assert_eq!(ModelInfo::parse(xml).unwrap_err(), expected, "{xml}");
    }
    let xml = "<fmiModelDescription guid=\"g\"><x></fmiModelDescription>";
    match ModelInfo::parse(xml) {
        Err(DescriptionError::Xml(XmlError::NotWellFormed { .. })) => {}
        other => panic!("{xml}: {other:?}"),
    }
}
