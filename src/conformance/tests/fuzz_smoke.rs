//! A short run of the stable mutation fuzzer (`fuzz-fmu`, see fuzz/README.md) on
//! both harnesses, from the committed corpus in fuzz/corpus/, against the packaged
//! FMUs: every seed (the regression inputs among them) and a fixed number of
//! mutations with a fixed seed. Longer runs, and the libFuzzer targets, are in
//! fuzz/README.md.

fn run(harness: &str, runs: &str) {
    fmu_build::ensure_packaged();
    let artifacts = std::env::temp_dir().join(format!("fuzz-fmu-{harness}-{}", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_fuzz-fmu"))
        .args([harness, "--runs", runs, "--seed", "20261213"])
        .arg("--artifacts")
        .arg(&artifacts)
        .output()
        .expect("fuzz-fmu runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let _ = std::fs::remove_dir_all(&artifacts);
    assert!(out.status.success(), "{stdout}{stderr}");
    assert!(stdout.contains("no violation"), "{stdout}");
    println!("{}", stdout.trim());
}

#[test]
fn deserialize_state_fuzz_smoke() {
    run("deserialize_state", "200000");
}

#[test]
fn call_sequence_fuzz_smoke() {
    run("call_sequence", "20000");
}
