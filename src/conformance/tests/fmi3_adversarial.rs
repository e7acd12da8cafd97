//! The conformance suite on the packaged FMI 3.0 FMUs, through their C ABI: generated
//! adversarial call sequences of every FMI 3.0 function (Co-Simulation and, for the
//! plant, Model Exchange instances side by side) checked against the driver's model
//! of the FMI 3.0 state machines (`conformance::adversary::fmi3`), run on eight
//! threads at once; after each sequence a legal reference run on a new instance must
//! give the bits of a clean run. Then eight threads of legal runs give the results of
//! the same runs done one after another, and mutated serialized states are refused or
//! restored as the FMI 3.0 state machine says (state fuzzing).

use conformance::adversary::fmi3::{Driver3, Target3};
use conformance::adversary::{Foreign, LegalCalls, Sequence, Stats, Status, XorShift};
use conformance::fuzzing;
use fmi3_host::{Fmu3, RawFunctions, RAW_FUNCTION_NAMES};
use fmu_build::FmuSpec;
use std::sync::Barrier;
use std::time::Instant;

/// Sequences per FMU (over all threads), and the most calls in one.
const SEQUENCES: u64 = 8_000;
const MAX_CALLS: usize = 120;
const THREADS: u64 = 8;
const REFERENCE_STEPS: usize = 20;

struct Loaded {
    fmu: Fmu3,
    raw: RawFunctions,
    spec: FmuSpec,
}

fn load(spec: FmuSpec) -> Loaded {
    fmu_build::ensure_packaged();
    let path = fmu_build::fmi3::fmu3_path(&spec);
    let fmu = Fmu3::load(&path).unwrap_or_else(|e| panic!("loading {}: {e}", path.display()));
    let raw = fmu.raw_functions().unwrap_or_else(|e| panic!("{e}"));
    Loaded { fmu, raw, spec }
}

impl Loaded {
    fn target(&self) -> Target3<'_> {
        let resources = self
            .fmu
            .dir
            .join("resources")
            .to_string_lossy()
            .into_owned();
        let t = Target3::new(
            &self.raw,
            fmu_build::fmi3::description(&self.spec),
            resources,
        );
        assert_eq!(
            t.token, self.fmu.info.instantiation_token,
            "the description is the FMU's"
        );
        t
    }
}

fn sequences(spec: FmuSpec, other: FmuSpec, seed_base: u64) -> Stats {
    let started = Instant::now();
    let (this, that) = (load(spec), load(other));
    let other_target = that.target();
    let (foreign_state, foreign_bytes) = other_target.sample_state().unwrap();
    let mut target = this.target();
    target.foreign = Foreign {
        state: foreign_state,
        bytes: foreign_bytes,
        identity: other_target.token.clone(),
    };
    let id = spec.model_identifier();
    let clean = target.reference_run(REFERENCE_STEPS).unwrap();
    let per_thread = SEQUENCES / THREADS;
    let barrier = Barrier::new(THREADS as usize);
    let runs: Vec<Stats> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|k| {
                let (target, clean, barrier) = (&target, &clean, &barrier);
                scope.spawn(move || {
                    barrier.wait();
                    let mut stats = Stats::default();
                    for j in 0..per_thread {
                        let seed = seed_base + k * per_thread + j;
                        let mut driver = Driver3::new(target);
                        if let Err(v) = driver.run_sequence(&mut XorShift::new(seed), MAX_CALLS) {
                            panic!("{id}, seed {seed}: {v}");
                        }
                        stats.add(driver.stats());
                        drop(driver);
                        let after = target.reference_run(REFERENCE_STEPS).unwrap();
                        assert!(
                            after == *clean,
                            "{id}, seed {seed}: the reference run after the sequence differs from a clean run"
                        );
                    }
                    stats
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let mut stats = Stats::default();
    for s in &runs {
        stats.add(s);
    }
    // The foreign state goes back to its own FMU.
    fuzzing::free_state3(&other_target, foreign_state);

    let never = stats.never_called(RAW_FUNCTION_NAMES);
    let [ok, discard, error] =
        [Status::Ok, Status::Discard, Status::Error].map(|s| stats.statuses[s.index()]);
    println!(
        "adversarial FMI 3.0 {id}: {} sequences on {THREADS} threads, {} calls ({ok} fmi3OK, {discard} fmi3Discard, {error} fmi3Error) of {} of the {} functions, in {:.1} s",
        per_thread * THREADS,
        stats.calls,
        RAW_FUNCTION_NAMES.len() - never.len(),
        RAW_FUNCTION_NAMES.len(),
        started.elapsed().as_secs_f64()
    );
    print!("{}", stats.per_function_table(RAW_FUNCTION_NAMES, "fmi3"));
    assert!(never.is_empty(), "{id}: never called: {never:?}");
    assert!(
        ok > 0 && discard > 0 && error > 0,
        "{id}: every outcome occurs: {:?}",
        stats.statuses
    );
    let others: u64 = [
        Status::Warning,
        Status::Fatal,
        Status::Pending,
        Status::Invalid,
    ]
    .iter()
    .map(|s| stats.statuses[s.index()])
    .sum();
    assert_eq!(others, 0, "no fmi3Warning, fmi3Fatal or invalid status");
    stats
}

#[test]
fn random_fmi3_call_sequences_puma560_on_eight_threads() {
    let s = sequences(fmu_build::fmi3::PUMA560, fmu_build::fmi3::AFTC, 0x3eed_0000);
    assert!(s.calls >= 300_000, "{} calls", s.calls);
    // Model Exchange was reached: integrator steps were completed and accepted.
    let k = fmi3_host::RawFunction::fmi3CompletedIntegratorStep as usize;
    assert!(
        s.ok_per_function[k] > 100,
        "{} accepted integrator steps",
        s.ok_per_function[k]
    );
}

#[test]
fn random_fmi3_call_sequences_aftc_on_eight_threads() {
    let s = sequences(fmu_build::fmi3::AFTC, fmu_build::fmi3::PUMA560, 0x3af7_0000);
    assert!(s.calls >= 300_000, "{} calls", s.calls);
}

/// Parameters of run `k`: different for every thread.
fn parameters(spec: &FmuSpec, k: usize) -> Vec<(&'static str, f64)> {
    conformance::adversary::Target::run_parameters(spec.model_identifier(), k)
}

#[test]
fn eight_threads_give_the_sequential_fmi3_results() {
    const STEPS: usize = 1_500;
    for spec in fmu_build::fmi3::ALL {
        let loaded = load(spec);
        let target = loaded.target();
        let sequential: Vec<Vec<u64>> = (0..8)
            .map(|k| target.run(&parameters(&spec, k), STEPS).unwrap())
            .collect();
        for k in 1..8 {
            assert_ne!(
                sequential[k], sequential[0],
                "the parameters of run {k} make a difference"
            );
        }
        let barrier = Barrier::new(8);
        let parallel: Vec<Vec<u64>> = std::thread::scope(|scope| {
            let handles: Vec<_> = (0..8)
                .map(|k| {
                    let (target, barrier) = (&target, &barrier);
                    scope.spawn(move || {
                        barrier.wait();
                        target.run(&parameters(&spec, k), STEPS).unwrap()
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for k in 0..8 {
            assert!(
                parallel[k] == sequential[k],
                "{} run {k}: the threaded run differs from the sequential one",
                spec.model_identifier()
            );
        }
    }
}

/// Serialized states of each FMU, mutated (bit flips, truncation, extension, noise,
/// the other FMU's), fed to fmi3DeserializeFMUState: each refused with fmi3Error and a
/// message, or accepted, restored, usable and serialized back to a fixed point.
#[test]
fn mutated_fmi3_states_are_refused_or_restored() {
    use conformance::adversary::Entropy;
    for (spec, other) in [
        (fmu_build::fmi3::PUMA560, fmu_build::fmi3::AFTC),
        (fmu_build::fmi3::AFTC, fmu_build::fmi3::PUMA560),
    ] {
        let (this, that) = (load(spec), load(other));
        let target = this.target();
        let (state, good) = target.sample_state().unwrap();
        fuzzing::free_state3(&target, state);
        let (foreign_state, foreign) = that.target().sample_state().unwrap();
        fuzzing::free_state3(&that.target(), foreign_state);
        let mut rng = XorShift::new(0x5747_e000);
        let (mut refused, mut accepted) = (0, 0);
        for k in 0..20_000 {
            let mut bytes = if k % 50 == 0 {
                foreign.clone()
            } else {
                good.clone()
            };
            match rng.below(6) {
                0 => bytes.truncate(rng.below(bytes.len())),
                1 => bytes.push(rng.below(256) as u8),
                2 => bytes = (0..rng.below(300)).map(|_| rng.below(256) as u8).collect(),
                3 if k % 7 == 0 => {}
                _ => {
                    for _ in 0..1 + rng.below(3) {
                        let at = rng.below(bytes.len());
                        bytes[at] ^= 1 << rng.below(8);
                    }
                }
            }
            match fuzzing::deserialize_state3(&target, &bytes) {
                Some(_) => refused += 1,
                None => accepted += 1,
            }
        }
        println!(
            "FMI 3.0 state fuzzing {}: {refused} refused, {accepted} accepted",
            spec.model_identifier()
        );
        assert!(
            refused > 10_000 && accepted > 100,
            "{refused} refused, {accepted} accepted"
        );
    }
}
