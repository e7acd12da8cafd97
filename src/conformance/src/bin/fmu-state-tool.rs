//! Restores a serialized FMU state in a process of its own and continues the run,
//! for the tests of FMU state serialization across processes
//! (`src/conformance/tests/fmu_state.rs`).
//!
//! `fmu-state-tool <file.fmu> <state.bin> <steps>`: loads the FMU, instantiates it,
//! deserializes the bytes of `state.bin` (fmi2DeSerializeFMUstate), restores them
//! (fmi2SetFMUstate), steps `steps` times by 1 ms from the state's time with the
//! inputs of `conformance::adversary::LegalCalls::reference_input`, and prints the bits
//! of every computed output after each step, one hexadecimal word a line.
//!
//! Exit status: 0 on success, 2 when the FMU refuses the bytes (its message on
//! stderr), 1 on any other failure.

use conformance::adversary::{LegalCalls, Target};
use conformance::tools::ToolError;
use fmi2_export::ffi::Fmi2Status;
use fmi2_host::Fmu;
use std::ffi::c_char;
use std::path::PathBuf;
use std::process::ExitCode;

/// Restores a serialized FMU state in this process and continues the run.
#[derive(clap::Parser)]
#[command(name = "fmu-state-tool")]
struct Cli {
    /// The packaged FMU
    fmu: PathBuf,
    /// The serialized state
    state: PathBuf,
    /// Steps of 1 ms after the restore
    steps: usize,
}

/// Why the tool failed: the FMU refused the bytes (exit status 2), or anything else
/// (exit status 1).
#[derive(Debug, thiserror::Error)]
enum Failure {
    #[error("fmi2DeSerializeFMUstate returned {status:?}: {log}")]
    Refused { status: Fmi2Status, log: String },
    #[error(transparent)]
    Tool(#[from] ToolError),
}

fn run() -> Result<Vec<u64>, Failure> {
    // Exit status 1 for a wrong command line too: 2 means the FMU refused the bytes.
    let cli = <Cli as clap::Parser>::try_parse().map_err(|e| ToolError::Usage(e.to_string()))?;
    let steps = cli.steps;
    let bytes = std::fs::read(&cli.state).map_err(ToolError::io(&cli.state))?;
    let fmu = Fmu::load(&cli.fmu).map_err(ToolError::from)?;
    let spec = fmu_build::ALL
        .into_iter()
        .find(|s| s.model_identifier() == fmu.info.model_identifier)
        .ok_or_else(|| {
            ToolError::Usage(format!(
                "{}: not an FMU of this project",
                fmu.info.model_identifier
            ))
        })?;
    let target = Target::new(&fmu.functions, &spec, fmu.resource_uri());
    let inst = fmu
        .instantiate("fmu-state-tool", false)
        .map_err(ToolError::from)?;
    let f = inst.f();
    let mut state = std::ptr::null_mut();
    // SAFETY: `bytes` holds bytes.len() bytes; `state` a live local.
    let st = unsafe {
        (f.fmi2DeSerializeFMUstate)(
            inst.component,
            bytes.as_ptr() as *const c_char,
            bytes.len(),
            &mut state,
        )
    };
    if st != Fmi2Status::Ok {
        let log = inst.log.messages().join("; ");
        return Err(Failure::Refused { status: st, log });
    }
    // SAFETY: the state just made, restored and freed once.
    let st = unsafe { (f.fmi2SetFMUstate)(inst.component, state) };
    // SAFETY: as above.
    let _ = unsafe { (f.fmi2FreeFMUstate)(inst.component, &mut state) };
    if st != Fmi2Status::Ok {
        let log = inst.log.messages().join("; ");
        let what = format!("fmi2SetFMUstate returned {st:?}: {log}");
        return Err(ToolError::Failed(what).into());
    }
    let mut t = 0.0;
    // SAFETY: a live local out-argument.
    let st = unsafe { (f.fmi2GetRealStatus)(inst.component, 2, &mut t) };
    if st != Fmi2Status::Ok {
        let what = format!("fmi2GetRealStatus returned {st:?}");
        return Err(ToolError::Failed(what).into());
    }
    // SAFETY: a live instance of this FMU.
    let bits = unsafe { target.drive(inst.component, t, steps) }.map_err(ToolError::from)?;
    Ok(bits)
}

fn main() -> ExitCode {
    match run() {
        Ok(bits) => {
            let mut out = String::with_capacity(bits.len() * 17);
            for b in bits {
                out.push_str(&format!("{b:016x}\n"));
            }
            print!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("fmu-state-tool: {e}");
            ExitCode::from(match e {
                Failure::Refused { .. } => 2,
                Failure::Tool(_) => 1,
            })
        }
    }
}
