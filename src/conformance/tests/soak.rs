//! The soak binary (`src/conformance/src/bin/soak.rs`) natively, shortened: 200 instance
//! lifecycles of each FMU and a closed loop of 60,000 steps (one simulated minute),
//! with the resident set size checked for growth after warm-up. The full run (1,000
//! cycles, 10 simulated minutes) and the valgrind leak check are in
//! `scripts/memcheck.sh`.

use std::collections::HashMap;

#[test]
fn instance_lifecycles_and_a_long_loop_do_not_grow_the_rss() {
    fmu_build::ensure_packaged();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_soak"))
        .args([
            "--cycles",
            "200",
            "--loop-steps",
            "60000",
            "--max-growth-kib",
            "512",
        ])
        .output()
        .expect("the soak binary runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "soak failed: {stdout}{stderr}");
    let rss: HashMap<&str, u64> = stdout
        .lines()
        .filter_map(|l| {
            let (k, v) = l.split_once(' ')?;
            Some((k, v.parse().ok()?))
        })
        .collect();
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
