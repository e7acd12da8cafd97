//! What `Fmu::load` says about files that are not FMUs (each error names the file).

use fmi2_host::{BinaryError, DescriptionError, Fmu, LibraryError, LoadError};
use std::io::Write;

fn temp(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("fmi2-host-load-{}-{name}", std::process::id()))
}

#[test]
fn refusals_say_which_file_and_what() {
    let missing = temp("missing.fmu");
    match Fmu::load(&missing) {
        Err(e @ LoadError::Open(..)) => assert!(e.to_string().contains("missing.fmu"), "{e}"),
        other => panic!("{:?}", other.err()),
    }

    let not_zip = temp("text.fmu");
    std::fs::write(&not_zip, "not an archive").unwrap();
    match Fmu::load(&not_zip) {
        Err(e @ LoadError::Archive(..)) => assert!(e.to_string().contains("text.fmu"), "{e}"),
        other => panic!("{:?}", other.err()),
    }

    let zip_with = |name: &str, entries: &[(&str, &str)]| {
        let path = temp(name);
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        for (entry, text) in entries {
            zip.start_file(*entry, zip::write::SimpleFileOptions::default())
                .unwrap();
            zip.write_all(text.as_bytes()).unwrap();
        }
        zip.finish().unwrap();
        path
    };
    let empty = zip_with("empty.fmu", &[("readme.txt", "no description")]);
    match Fmu::load(&empty) {
        Err(e @ LoadError::Open(..)) => {
            assert!(e.to_string().contains("modelDescription.xml"), "{e}")
        }
        other => panic!("{:?}", other.err()),
    }
    let bad = zip_with(
        "bad.fmu",
        &[("modelDescription.xml", "<fmiModelDescription/>")],
    );
    match Fmu::load(&bad) {
        Err(LoadError::ModelDescription(file, e)) => {
            assert!(file.ends_with("bad.fmu"), "{file}");
            assert_eq!(
                e,
                DescriptionError::NoAttribute {
                    element: "fmiModelDescription",
                    attribute: "guid"
                }
            );
        }
        other => panic!("{:?}", other.err()),
    }
    let no_binary = zip_with(
        "nobinary.fmu",
        &[(
            "modelDescription.xml",
            "<fmiModelDescription guid=\"g\"><CoSimulation modelIdentifier=\"Nothing\"/></fmiModelDescription>",
        )],
    );
    match Fmu::load(&no_binary) {
        Err(LoadError::Binary(file, BinaryError::Library(LibraryError::Open(_)))) => {
            assert!(file.ends_with("Nothing.so"), "{file}")
        }
        other => panic!("{:?}", other.err()),
    }
    for p in [not_zip, empty, bad, no_binary] {
        let _ = std::fs::remove_file(p);
    }
}
