//! Generated adversarial call sequences against both packaged FMUs, through their
//! C ABI: all 34 FMI 2.0 Co-Simulation functions in legal and illegal orders with
//! hostile arguments (see `conformance::adversary` for what is generated and what is
//! checked after every call). Fixed seeds: a failure names its seed and the calls
//! that led to it, and reruns identically.
//!
//! After each sequence every instance and state it made is freed and a short legal
//! reference run on a new instance must give the bits of a clean run: nothing of
//! one instance leaks into another.

use conformance::adversary::{
    Driver, Foreign, LegalCalls, Sequence, Stats, Target, XorShift, CALLS,
};
use fmi2_host::{Fmu, FUNCTION_NAMES};
use fmu_build::FmuSpec;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use compliance::support::load;

/// Sequences per FMU, and the most calls in one (their number is drawn in 5..MAX).
const SEQUENCES: u64 = 10_000;
const MAX_CALLS: usize = 120;
const REFERENCE_STEPS: usize = 20;

/// Aborts the process (with the count) if no call completes for a minute: a hang
/// of the FMU must fail the test, not stall it.
fn watchdog() {
    static STARTED: std::sync::Once = std::sync::Once::new();
    STARTED.call_once(|| {
        std::thread::spawn(|| {
            let mut last = CALLS.load(Ordering::Relaxed);
            loop {
                std::thread::sleep(Duration::from_secs(60));
                let now = CALLS.load(Ordering::Relaxed);
                if now == last {
                    eprintln!(
                        "adversarial: no FMI call returned for 60 s after {now} calls: a hang"
                    );
                    std::process::abort();
                }
                last = now;
            }
        });
    });
}

fn run(spec: FmuSpec, other: FmuSpec, seed_base: u64) -> Stats {
    watchdog();
    let started = Instant::now();
    let fmu = load(&spec);
    let other_fmu = load(&other);
    let id = spec.model_identifier();
    let other_target = Target::new(&other_fmu.functions, &other, other_fmu.resource_uri());
    let (foreign_state, foreign_bytes) = other_target.sample_state().unwrap();
    let mut target = Target::new(&fmu.functions, &spec, fmu.resource_uri());
    assert_eq!(target.guid, fmu.info.guid, "the description is the FMU's");
    target.foreign = Foreign {
        state: foreign_state,
        bytes: foreign_bytes,
        identity: other_target.guid.clone(),
    };

    let clean = target.reference_run(REFERENCE_STEPS).unwrap();
    let mut stats = Stats::default();
    for k in 0..SEQUENCES {
        let seed = seed_base + k;
        let mut rng = XorShift::new(seed);
        let mut driver = Driver::new(&target);
        if let Err(v) = driver.run_sequence(&mut rng, MAX_CALLS) {
            panic!("{id}, seed {seed}: {v}");
        }
        stats.add(driver.stats());
        drop(driver);
        let after = target.reference_run(REFERENCE_STEPS).unwrap();
        assert!(
            after == clean,
            "{id}, seed {seed}: the reference run after the sequence differs from a clean run"
        );
    }
    // The foreign state goes back to its own FMU.
    free_states(&other_fmu, &[foreign_state]);

    let never = stats.never_called(&FUNCTION_NAMES);
    println!(
        "adversarial {id}: {SEQUENCES} sequences, {} calls ({} fmi2OK, {} fmi2Discard, {} fmi2Error) of all {} functions, in {:.1} s",
        stats.calls,
        stats.statuses[0],
        stats.statuses[2],
        stats.statuses[3],
        FUNCTION_NAMES.len() - never.len(),
        started.elapsed().as_secs_f64()
    );
    print!("{}", stats.per_function_table(&FUNCTION_NAMES, "fmi2"));
    assert!(never.is_empty(), "{id}: never called: {never:?}");
    assert!(
        stats.statuses[0] > 0 && stats.statuses[2] > 0 && stats.statuses[3] > 0,
        "{id}: every outcome occurs: {:?}",
        stats.statuses
    );
    assert_eq!(
        stats.statuses[4] + stats.statuses[5],
        0,
        "no fmi2Fatal or fmi2Pending"
    );
    stats
}

fn free_states(fmu: &Fmu, states: &[*mut std::ffi::c_void]) {
    let inst = fmu.instantiate("free states", false).unwrap();
    for s in states {
        let mut p = *s;
        let st = unsafe { (inst.f().fmi2FreeFMUstate)(inst.component, &mut p) };
        assert_eq!(st, fmi2_export::ffi::Fmi2Status::Ok);
    }
}

#[test]
fn random_call_sequences_puma560() {
    let s = run(fmu_build::PUMA560, fmu_build::AFTC, 0x5eed_0000);
    assert!(s.calls >= 400_000, "{} calls", s.calls);
}

#[test]
fn random_call_sequences_aftc() {
    let s = run(fmu_build::AFTC, fmu_build::PUMA560, 0xaf7c_0000);
    assert!(s.calls >= 400_000, "{} calls", s.calls);
}
