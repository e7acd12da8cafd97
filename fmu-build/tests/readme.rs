//! The README's generated parts are current, and its test command is what CI runs.

#[test]
fn readme_parameter_table_is_current() {
    let path = fmu_build::workspace_root().join("README.md");
    let readme = std::fs::read_to_string(&path).expect("README.md");
    let current = fmu_build::docs::readme_with_parameters(&readme, &fmu_build::AFTC.description())
        .expect("markers present");
    assert!(
        current == readme,
        "README.md's parameter table is out of date: run `cargo run -p fmu-build -- --write-readme`"
    );
    assert!(readme.contains("| `K1` |"), "the table lists the gains");
}

#[test]
fn ci_runs_the_readme_test_command() {
    let root = fmu_build::workspace_root();
    let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md");
    let ci = std::fs::read_to_string(root.join(".ci/run")).expect(".ci/run");
    assert!(readme.contains("bash tests/run.sh"));
    assert!(ci.contains("bash tests/run.sh"));
}

#[test]
fn committed_model_descriptions_are_current() {
    for spec in fmu_build::ALL {
        fmu_build::check_committed_description(&spec).unwrap();
    }
}
