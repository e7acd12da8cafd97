//! A mutation fuzzer of the FMI boundary that runs on the stable toolchain: the two
//! harnesses of `conformance::fuzzing` fed with mutations of the corpus in
//! `fuzz/corpus/<target>/` (the libFuzzer targets in `fuzz/` use the same harnesses
//! and corpus; see `fuzz/README.md`).
//!
//! ```text
//! fuzz-fmu deserialize_state|call_sequence [--runs N] [--seconds S] [--seed X]
//!          [--corpus DIR] [--artifacts DIR] [--in-process]
//! fuzz-fmu write-corpus [DIR]
//! ```
//!
//! Each execution mutates one corpus entry (bit flips, interesting bytes and words,
//! truncation, extension, insertion and deletion of chunks, splicing with another
//! entry, random lengths; for serialized states, half the time the size field and
//! checksum are then made consistent so that the payload checks are reached) and
//! runs the harness on it for both FMUs. Deserialization inputs that draw a refusal
//! message not seen before (digits ignored) join the in-memory corpus: a cheap
//! stand-in for coverage feedback. A panic of the harness (a violated property: a
//! crash, a wrong status, a NaN output, a state that does not round-trip) saves the
//! input under `fuzz/artifacts/<target>/` and exits with status 1.
//!
//! By default the packaged FMUs (target/fmu) are loaded; `--in-process` calls the
//! models linked into this binary instead. `write-corpus` writes the seed corpus
//! from real runs of the packaged FMUs.

use conformance::adversary::{Entropy, LegalCalls, Target, XorShift};
use conformance::fuzzing;
use conformance::tools::ToolError;
use fmi2_host::{Fmu, Functions};
use fmu_build::{FmuSpec, AFTC, PUMA560};
use std::collections::HashSet;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::{Duration, Instant};

#[derive(Clone, Copy, PartialEq)]
enum Harness {
    Deserialize,
    Calls,
}

impl Harness {
    fn name(self) -> &'static str {
        match self {
            Harness::Deserialize => "deserialize_state",
            Harness::Calls => "call_sequence",
        }
    }
}

struct Options {
    harness: Harness,
    runs: Option<u64>,
    seconds: Option<f64>,
    seed: u64,
    corpus: PathBuf,
    artifacts: PathBuf,
    in_process: bool,
}

fn fuzz_dir() -> PathBuf {
    fmu_build::workspace_root().join("fuzz")
}

/// A mutation fuzzer of the FMI boundary on the stable toolchain.
#[derive(clap::Parser)]
#[command(name = "fuzz-fmu")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand)]
enum Command {
    /// Fuzz fmi2DeSerializeFMUstate with mutated serialized states
    #[command(name = "deserialize_state")]
    DeserializeState(FuzzArgs),
    /// Fuzz call sequences (the adversarial driver's choices)
    #[command(name = "call_sequence")]
    CallSequence(FuzzArgs),
    /// Write the seed corpus from real runs of the packaged FMUs
    #[command(name = "write-corpus")]
    WriteCorpus {
        /// Where (default fuzz/corpus)
        dir: Option<PathBuf>,
    },
}

#[derive(clap::Args)]
struct FuzzArgs {
    /// Stop after N executions
    #[arg(long, value_name = "N")]
    runs: Option<u64>,
    /// Stop after S seconds
    #[arg(long, value_name = "S")]
    seconds: Option<f64>,
    /// Seed of the mutations
    #[arg(long, value_name = "X", default_value_t = 1)]
    seed: u64,
    /// The corpus (default fuzz/corpus/<target>)
    #[arg(long, value_name = "DIR")]
    corpus: Option<PathBuf>,
    /// Where failing inputs are saved (default fuzz/artifacts/<target>)
    #[arg(long, value_name = "DIR")]
    artifacts: Option<PathBuf>,
    /// Call the models linked into this binary instead of the packaged FMUs
    #[arg(long)]
    in_process: bool,
}

fn options(harness: Harness, a: FuzzArgs) -> Options {
    Options {
        harness,
        runs: a.runs,
        seconds: a.seconds,
        seed: a.seed,
        corpus: a
            .corpus
            .unwrap_or_else(|| fuzz_dir().join("corpus").join(harness.name())),
        artifacts: a
            .artifacts
            .unwrap_or_else(|| fuzz_dir().join("artifacts").join(harness.name())),
        in_process: a.in_process,
    }
}

fn read_corpus(dir: &Path) -> Result<Vec<Vec<u8>>, ToolError> {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(ToolError::io(dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect();
    entries.sort();
    entries
        .iter()
        .map(|p| std::fs::read(p).map_err(ToolError::io(p)))
        .collect()
}

const INTERESTING_BYTES: [u8; 8] = [0, 1, 2, 0x7f, 0x80, 0xfe, 0xff, 0x10];
const INTERESTING_WORDS: [u64; 9] = [
    0,
    1,
    2,
    0xff,
    0x7fff_ffff,
    0x8000_0000,
    u32::MAX as u64,
    i64::MAX as u64,
    u64::MAX,
];
const INTERESTING_REALS: [f64; 8] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    -0.0,
    1e308,
    -1.0,
    5e-324,
    1e-3,
];

/// One to four mutations of `input` (with `other` for splicing).
fn mutate(rng: &mut XorShift, input: &[u8], other: &[u8], harness: Harness) -> Vec<u8> {
    let mut b = input.to_vec();
    if rng.chance(2) {
        // A random input of a random length.
        let n = rng.below(600);
        return (0..n).map(|_| rng.next_u64() as u8).collect();
    }
    for _ in 0..1 + rng.below(4) {
        let len = b.len();
        match rng.below(11) {
            0 if len > 0 => {
                let i = rng.below(len);
                b[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                b[i] = INTERESTING_BYTES[rng.below(INTERESTING_BYTES.len())];
            }
            2 if len > 0 => {
                let i = rng.below(len);
                b[i] = rng.next_u64() as u8;
            }
            3 if len >= 8 => {
                let i = rng.below(len - 7);
                let w = INTERESTING_WORDS[rng.below(INTERESTING_WORDS.len())];
                let width = [1usize, 4, 8][rng.below(3)];
                b[i..i + width].copy_from_slice(&w.to_le_bytes()[..width]);
            }
            4 if len >= 8 => {
                let i = rng.below(len - 7);
                let x = INTERESTING_REALS[rng.below(INTERESTING_REALS.len())];
                b[i..i + 8].copy_from_slice(&x.to_le_bytes());
            }
            5 => b.truncate(rng.below(len + 1)),
            6 => {
                let n = 1 + rng.below(32);
                b.extend((0..n).map(|_| rng.next_u64() as u8));
            }
            7 => {
                let at = rng.below(len + 1);
                let n = 1 + rng.below(16);
                let chunk: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
                b.splice(at..at, chunk);
            }
            8 if len > 0 => {
                let at = rng.below(len);
                let n = 1 + rng.below((len - at).min(16));
                b.drain(at..at + n);
            }
            9 => {
                // Splice: a prefix of this entry, a suffix of the other.
                let cut_a = rng.below(len + 1);
                let cut_b = rng.below(other.len() + 1);
                b.truncate(cut_a);
                b.extend_from_slice(&other[cut_b..]);
            }
            _ if len >= 8 => {
                // Copy a chunk of itself elsewhere.
                let from = rng.below(len);
                let n = 1 + rng.below((len - from).min(24));
                let to = rng.below(len - n + 1);
                let chunk = b[from..from + n].to_vec();
                b[to..to + n].copy_from_slice(&chunk);
            }
            _ => {}
        }
    }
    if harness == Harness::Deserialize && b.len() >= 28 && rng.chance(50) {
        // Make the header's size and the checksum agree with the mutated bytes.
        let n = b.len();
        b[12..20].copy_from_slice(&(n as u64).to_le_bytes());
        let sum = fmi2_export::state::checksum(&b[..n - 8]);
        b[n - 8..].copy_from_slice(&sum.to_le_bytes());
    }
    b
}

/// The kind of refusal: the first words of the reason, up to its first number,
/// GUID or value ("truncated:", "fault_scenario", "checksum mismatch: the bytes").
fn feature(message: &str) -> String {
    let reason = message.split_once("refused: ").map_or(message, |(_, r)| r);
    let head: String = reason
        .chars()
        .take_while(|c| !(c.is_ascii_digit() || matches!(c, '{' | '=' | '-')))
        .collect();
    // At most four words: what follows may quote the damaged bytes.
    head.split_whitespace()
        .take(4)
        .collect::<Vec<_>>()
        .join(" ")
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "panic".into())
}

fn save_artifact(dir: &Path, data: &[u8]) -> PathBuf {
    let _ = std::fs::create_dir_all(dir);
    let path = dir.join(format!("crash-{:016x}", fmi2_export::state::checksum(data)));
    let _ = std::fs::write(&path, data);
    path
}

struct Loaded {
    /// Keeps the dlopened copies (and their folders) alive.
    _fmus: Vec<Fmu>,
    functions: Vec<(&'static FmuSpec, *const Functions)>,
}

fn load(in_process: bool) -> Result<Loaded, ToolError> {
    static SPECS: [FmuSpec; 2] = [PUMA560, AFTC];
    if in_process {
        let f: Vec<(&'static FmuSpec, *const Functions)> = vec![
            (
                &SPECS[0],
                Box::leak(Box::new(conformance::inprocess::functions::<
                    fmu_models::Puma560Fmu,
                >())) as *const _,
            ),
            (
                &SPECS[1],
                Box::leak(Box::new(conformance::inprocess::functions::<
                    fmu_models::AftcFmu,
                >())) as *const _,
            ),
        ];
        return Ok(Loaded {
            _fmus: Vec::new(),
            functions: f,
        });
    }
    let fmus: Vec<Fmu> = SPECS
        .iter()
        .map(|s| Fmu::load(&fmu_build::fmu_path(s)))
        .collect::<Result<_, _>>()?;
    let functions = SPECS
        .iter()
        .zip(&fmus)
        .map(|(s, f)| (s, &f.functions as *const Functions))
        .collect();
    Ok(Loaded {
        _fmus: fmus,
        functions,
    })
}

fn fuzz(o: Options) -> Result<bool, ToolError> {
    let loaded = load(o.in_process)?;
    // SAFETY: the tables live in `loaded` (or are leaked) for the whole run.
    let targets: Vec<Target<'_>> = loaded
        .functions
        .iter()
        .map(|(spec, f)| {
            // The resource location is only checked for its form.
            Target::new(unsafe { &**f }, *spec, "file:///fuzz-fmu/resources".into())
        })
        .collect();
    let mut corpus = read_corpus(&o.corpus)?;
    if corpus.is_empty() {
        corpus.push(Vec::new());
    }
    let seeds = corpus.len();
    let mut seen: HashSet<String> = HashSet::new();
    let mut rng = XorShift::new(o.seed);
    let started = Instant::now();
    let limit = o.seconds.map(Duration::from_secs_f64);
    let runs = o
        .runs
        .unwrap_or(if limit.is_some() { u64::MAX } else { 10_000 });
    // The harnesses report by panicking; keep the messages for the report only.
    std::panic::set_hook(Box::new(|_| {}));
    let mut execs = 0u64;
    let mut accepted = 0u64;
    while execs < runs && !matches!(limit, Some(l) if started.elapsed() >= l) {
        // The seeds first as they are, then mutations.
        let input = if (execs as usize) < corpus.len() {
            corpus[execs as usize].clone()
        } else {
            let a = rng.below(corpus.len());
            let b = rng.below(corpus.len());
            mutate(&mut rng, &corpus[a], &corpus[b], o.harness)
        };
        for t in &targets {
            let result =
                std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match o.harness {
                    Harness::Deserialize => fuzzing::deserialize_state(t, &input),
                    Harness::Calls => {
                        fuzzing::call_sequence(t, &input);
                        None
                    }
                }));
            match result {
                Ok(Some(message)) => {
                    if seen.insert(feature(&message)) && corpus.len() < 4096 {
                        corpus.push(input.clone());
                    }
                }
                Ok(None) => accepted += (o.harness == Harness::Deserialize) as u64,
                Err(payload) => {
                    let path = save_artifact(&o.artifacts, &input);
                    eprintln!(
                        "fuzz-fmu {}: {} violated a property after {execs} executions: {}\ninput saved to {}",
                        o.harness.name(),
                        t.description.definition.model_identifier,
                        panic_message(&*payload),
                        path.display()
                    );
                    return Ok(false);
                }
            }
        }
        execs += 1;
    }
    let secs = started.elapsed().as_secs_f64();
    println!(
        "fuzz-fmu {}: {execs} executions x {} FMUs in {secs:.1} s ({:.0}/s), {} seeds, corpus grew to {}, {} distinct refusals, {accepted} accepted states, no violation",
        o.harness.name(),
        targets.len(),
        execs as f64 / secs.max(1e-9),
        seeds,
        corpus.len(),
        seen.len()
    );
    Ok(true)
}

/// The seed corpus: serialized states of real runs in every phase, a few damaged
/// copies, and byte strings for the call-sequence driver.
fn write_corpus(dir: &Path) -> Result<(), ToolError> {
    use fmi2_export::ffi::Fmi2Status;
    use std::ffi::c_char;
    let states = dir.join("deserialize_state");
    let calls = dir.join("call_sequence");
    for d in [&states, &calls] {
        std::fs::create_dir_all(d).map_err(ToolError::io(d))?;
    }
    let mut written = 0;
    let mut write = |path: PathBuf, data: &[u8]| -> Result<(), ToolError> {
        written += 1;
        std::fs::write(&path, data).map_err(ToolError::io(&path))
    };
    for spec in [PUMA560, AFTC] {
        let fmu = Fmu::load(&fmu_build::fmu_path(&spec))?;
        let target = Target::new(&fmu.functions, &spec, fmu.resource_uri());
        let id = spec.model_identifier().to_lowercase();
        let take = |inst: &fmi2_host::Instance<'_>| -> Result<Vec<u8>, ToolError> {
            let f = inst.f();
            let mut s = std::ptr::null_mut();
            let mut size = 0usize;
            unsafe {
                if (f.fmi2GetFMUstate)(inst.component, &mut s) != Fmi2Status::Ok
                    || (f.fmi2SerializedFMUstateSize)(inst.component, s, &mut size)
                        != Fmi2Status::Ok
                {
                    return Err(ToolError::Failed("taking a state failed".into()));
                }
                let mut b = vec![0u8; size];
                let st = (f.fmi2SerializeFMUstate)(
                    inst.component,
                    s,
                    b.as_mut_ptr() as *mut c_char,
                    size,
                );
                (f.fmi2FreeFMUstate)(inst.component, &mut s);
                (st == Fmi2Status::Ok)
                    .then_some(b)
                    .ok_or(ToolError::Failed("serializing failed".into()))
            }
        };
        let mut inst = fmu.instantiate("corpus", false)?;
        write(states.join(format!("{id}-instantiated.bin")), &take(&inst)?)?;
        inst.setup_experiment(0.0, Some(30.0))?;
        inst.enter_initialization_mode()?;
        write(
            states.join(format!("{id}-initialization.bin")),
            &take(&inst)?,
        )?;
        inst.exit_initialization_mode()?;
        // SAFETY: a live instance of this FMU.
        unsafe { target.drive(inst.component, 0.0, 150) }?;
        let stepping = take(&inst)?;
        write(states.join(format!("{id}-step-complete.bin")), &stepping)?;
        inst.terminate()?;
        write(states.join(format!("{id}-terminated.bin")), &take(&inst)?)?;
        let _ = inst.enter_initialization_mode(); // not allowed: the error state
        write(states.join(format!("{id}-error.bin")), &take(&inst)?)?;
        // A failed step (Puma560: a torque that overflows the state).
        if spec.model_identifier() == "Puma560" {
            let mut inst = fmu.instantiate("corpus", false)?;
            inst.enter_initialization_mode()?;
            inst.exit_initialization_mode()?;
            let tau = fmu.info.vr3("tau")?;
            inst.set_real(&tau, &[1e300; 3])?;
            let _ = inst.do_step(0.0, 0.1);
            write(states.join(format!("{id}-step-failed.bin")), &take(&inst)?)?;
        }
        // Damaged copies.
        let n = stepping.len();
        write(
            states.join(format!("{id}-truncated.bin")),
            &stepping[..n / 2],
        )?;
        let mut flipped = stepping.clone();
        flipped[n / 3] ^= 4;
        write(states.join(format!("{id}-bit-flipped.bin")), &flipped)?;
        let mut trailing = stepping.clone();
        trailing.extend_from_slice(b"garbage");
        write(states.join(format!("{id}-trailing.bin")), &trailing)?;
    }
    let mut rng = XorShift::new(0xc0ffee);
    for k in 0..12 {
        let n = 32 << (k % 5);
        let bytes: Vec<u8> = (0..n).map(|_| rng.next_u64() as u8).collect();
        write(calls.join(format!("random-{k:02}.bin")), &bytes)?;
    }
    // A mostly legal run: choices that favour the calling sequence.
    write(calls.join("zeros.bin"), &[0u8; 256])?;
    println!(
        "fuzz-fmu: wrote {written} corpus entries under {}",
        dir.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    let result = match <Cli as clap::Parser>::parse().command {
        Command::WriteCorpus { dir } => {
            write_corpus(&dir.unwrap_or_else(|| fuzz_dir().join("corpus"))).map(|()| true)
        }
        Command::DeserializeState(a) => fuzz(options(Harness::Deserialize, a)),
        Command::CallSequence(a) => fuzz(options(Harness::Calls, a)),
    };
    conformance::tools::exit_code("fuzz-fmu", result)
}
