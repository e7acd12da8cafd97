//! Load and unload (the reload binary, `src/conformance/src/bin/reload.rs`, natively):
//! 200 cycles of unzip, dlopen, instantiate, 100 steps, FMU state, free, dlclose of each
//! packaged FMU, FMI 2.0 and FMI 3.0, grow the resident set size by at most 1 MiB per FMU, and every dlclose
//! takes the library out of the process. The same under valgrind (0 bytes definitely
//! lost) is in `scripts/memcheck.sh`.

#[test]
fn two_hundred_load_unload_cycles_grow_the_rss_by_at_most_1_mib_per_fmu() {
    fmu_build::ensure_packaged();
    let (rss, stdout) = conformance::tools::readings(
        env!("CARGO_BIN_EXE_reload"),
        &["--cycles", "200", "--max-growth-kib", "1024"],
    );
    assert_eq!(rss.get("cycles"), Some(&200), "{stdout}");
    let ids = fmu_build::ALL
        .iter()
        .map(|s| s.model_identifier().to_string())
        .chain(
            fmu_build::fmi3::ALL
                .iter()
                .map(|s| format!("fmi3_{}", s.model_identifier())),
        );
    for id in ids {
        let [start, warm, end] = ["start", "warm", "end"].map(|k| {
            *rss.get(format!("{id}_{k}").as_str())
                .unwrap_or_else(|| panic!("{id}_{k} missing: {stdout}"))
        });
        println!(
            "{id}: RSS {start} KiB before the first load, {warm} after it, {end} after 200 more load/unload cycles"
        );
        assert!(end <= warm + 1024, "{id}: grew by {} KiB", end - warm);
    }
}
