//! The binary and the archive.

use crate::common::*;
use compliance::support::{exported_symbols, tool_output};

#[test]
fn binary_dependencies_and_exports() {
    let fmu = load();
    let so = fmu.dir.join("binaries/linux64/Puma560.so");
    let so = so.to_str().unwrap();
    let allowed: BTreeSet<&str> = [
        "libc.so.6",
        "libm.so.6",
        "libgcc_s.so.1",
        "ld-linux-x86-64.so.2",
        "libpthread.so.0",
        "libdl.so.2",
        "librt.so.1",
    ]
    .into();
    let dynamic = tool_output("readelf", &["-d", "-W", so]);
    let needed: Vec<&str> = dynamic
        .lines()
        .filter(|l| l.contains("(NEEDED)"))
        .filter_map(|l| l.split('[').nth(1)?.split(']').next())
        .collect();
    assert!(needed.contains(&"libc.so.6"), "{dynamic}");
    for lib in &needed {
        assert!(allowed.contains(lib), "unexpected dependency {lib}");
    }
    let exported: BTreeSet<String> = exported_symbols(std::path::Path::new(so))
        .into_keys()
        .collect();
    // The plant declares Model Exchange too: its 10 functions besides the 34.
    let expected: BTreeSet<String> = FUNCTION_NAMES
        .into_iter()
        .chain(fmi2_host::MODEL_EXCHANGE_FUNCTION_NAMES)
        .map(String::from)
        .collect();
    assert_eq!(exported, expected, "exported symbols");
    assert_eq!(FUNCTION_NAMES.len(), 34);
}

/// The text of the archive's entry `name`.
fn read_entry(zip: &mut zip::ZipArchive<std::fs::File>, name: &str) -> String {
    use std::io::Read;
    let mut text = String::new();
    zip.by_name(name)
        .unwrap()
        .read_to_string(&mut text)
        .unwrap();
    text
}

#[test]
fn archive_layout_and_model_description() {
    let paths = fmu_build::ensure_packaged();
    let path = fmu_build::fmu_path(&fmu_build::PUMA560);
    assert!(paths.contains(&path));
    let file = std::fs::File::open(&path).unwrap();
    let mut zip = zip::ZipArchive::new(file).unwrap();
    let names: BTreeSet<String> = zip.file_names().map(String::from).collect();
    for required in [
        "modelDescription.xml",
        "binaries/linux64/Puma560.so",
        "documentation/index.html",
    ] {
        assert!(names.contains(required), "{required} missing: {names:?}");
    }
    for n in &names {
        assert!(!n.contains('\\'), "backslash in {n}");
        assert!(!n.starts_with('/'), "absolute entry {n}");
    }
    let xml = read_entry(&mut zip, "modelDescription.xml");
    // The generation date is the only difference to the description of the code.
    let key = " generationDateAndTime=\"";
    let start = xml.find(key).expect("generationDateAndTime is written") + key.len();
    let end = start + xml[start..].find('"').unwrap();
    let date = &xml[start..end];
    let b = date.as_bytes();
    assert!(
        date.len() == 20
            && b[4] == b'-'
            && b[7] == b'-'
            && b[10] == b'T'
            && b[13] == b':'
            && b[16] == b':'
            && b[19] == b'Z'
            && date
                .chars()
                .enumerate()
                .all(|(i, c)| [4, 7, 10, 13, 16, 19].contains(&i) || c.is_ascii_digit()),
        "generationDateAndTime {date} is not an xs:dateTime"
    );
    let without_date = format!("{}{}", &xml[..start - key.len()], &xml[end + 1..]);
    let description = fmu_build::PUMA560.description();
    assert_eq!(without_date, description.xml);
    // The GUID in the archive, in the code and in the binary agree.
    let fmu = load();
    assert_eq!(fmu.info.guid, description.guid);
    assert!(xml.contains(&format!("guid=\"{}\"", description.guid)));
    fmu.instantiate("guid", false)
        .expect("the binary accepts the XML's GUID");
    let html = read_entry(&mut zip, "documentation/index.html");
    assert!(
        html.contains("tau_actual"),
        "documentation lists the variables"
    );
}

#[test]
fn committed_model_descriptions_are_current() {
    for spec in fmu_build::ALL {
        fmu_build::check_committed_description(&spec).unwrap_or_else(|e| panic!("{e}"));
    }
}
