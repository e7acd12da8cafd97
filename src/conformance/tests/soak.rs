//! The soak binary (`src/conformance/src/bin/soak.rs`) natively, shortened: 200 instance
//! lifecycles of each FMU and a closed loop of 60,000 steps (one simulated minute),
//! with the resident set size checked for growth after warm-up. The full run (1,000
//! cycles, 10 simulated minutes) and the valgrind leak check are in
//! `scripts/memcheck.sh`.

#[test]
fn instance_lifecycles_and_a_long_loop_do_not_grow_the_rss() {
    fmu_build::ensure_packaged();
    let (rss, stdout) = conformance::tools::readings(
        env!("CARGO_BIN_EXE_soak"),
        &[
            "--cycles",
            "200",
            "--loop-steps",
            "60000",
            "--max-growth-kib",
            "512",
        ],
    );
    for key in [
        "start",
        "cycles_warm",
        "cycles_end",
        "loop_warm",
        "loop_end",
    ] {
        assert!(rss.contains_key(key), "{key} missing: {stdout}");
    }
    println!(
        "soak: RSS {} KiB at start, {} after warm-up, {} after 200 cycles per FMU, {} -> {} over the loop",
        rss["start"], rss["cycles_warm"], rss["cycles_end"], rss["loop_warm"], rss["loop_end"]
    );
    assert!(rss["cycles_end"] <= rss["cycles_warm"] + 512);
    assert!(rss["loop_end"] <= rss["loop_warm"] + 512);
}
