//! Load and unload cycles of the packaged FMUs, FMI 2.0 and FMI 3.0, as a master that
//! loads the library for every run does (fmpy's `simulate_fmu` in a parameter sweep),
//! with the resident set size sampled from /proc/self/statm (`tests/reload.rs`,
//! `scripts/memcheck.sh` under valgrind).
//!
//! `reload [--cycles N] [--max-growth-kib K]`
//!
//! For each FMU, one warm-up cycle and then N cycles (200) of: unzip, dlopen,
//! instantiate, initialize, 100 steps of 1 ms with changing inputs, an FMU state got,
//! serialized and freed, terminate, free, dlclose; each cycle checks that the library
//! has left the process (`dlopen(RTLD_NOLOAD)` finds it no more).
//!
//! Prints `<id>_start`, `<id>_warm` and `<id>_end` lines with the RSS in KiB (before
//! the warm-up cycle, after it, after the N cycles; `<id>` is `Puma560`, `Aftc`, and
//! `fmi3_Puma560`, `fmi3_Aftc` for FMI 3.0) and fails (exit 1) when an FMU's N cycles
//! grew the RSS by more than K KiB (1024).

use conformance::adversary::fmi3::Target3;
use conformance::adversary::{LegalCalls, Target};
use conformance::tools::{lifecycle, rss_kib, ToolError};
use fmi2_export::ffi::Fmi2Status;
use fmi2_host::Fmu;
use fmi3_host::Fmu3;
use fmu_build::FmuSpec;
use std::process::ExitCode;

fn arg(args: &[String], name: &str, default: u64) -> Result<u64, ToolError> {
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(i) => args
            .get(i + 1)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| ToolError::Usage(format!("{name} needs a number"))),
    }
}

fn still_loaded(id: &str, unloaded: bool) -> Result<(), ToolError> {
    if unloaded {
        Ok(())
    } else {
        Err(ToolError::Failed(format!(
            "{id}: the library is still loaded after dlclose"
        )))
    }
}

/// One load, run and unload of `spec`'s packaged FMI 2.0 FMU.
fn cycle(spec: &FmuSpec, k: u64) -> Result<(), ToolError> {
    let fmu = Fmu::load(&fmu_build::fmu_path(spec))?;
    let target = Target::new(&fmu.functions, spec, fmu.resource_uri());
    lifecycle(&fmu, &target, &format!("reload {k}"), |inst| {
        let f = &fmu.functions;
        let mut state = std::ptr::null_mut();
        let mut size = 0usize;
        // SAFETY: FMI calls on a live instance with valid pointers.
        unsafe {
            let ok = Fmi2Status::Ok;
            if (f.fmi2GetFMUstate)(inst.component, &mut state) != ok
                || (f.fmi2SerializedFMUstateSize)(inst.component, state, &mut size) != ok
            {
                return Err(ToolError::Failed("fmi2GetFMUstate failed".into()));
            }
            let mut bytes = vec![0 as std::ffi::c_char; size];
            if (f.fmi2SerializeFMUstate)(inst.component, state, bytes.as_mut_ptr(), size) != ok
                || (f.fmi2FreeFMUstate)(inst.component, &mut state) != ok
            {
                return Err(ToolError::Failed(
                    "serializing or freeing the FMU state failed".into(),
                ));
            }
        }
        Ok(())
    })?;
    drop(target);
    still_loaded(spec.model_identifier(), fmu.unload()?)
}

/// One load, run and unload of `spec`'s packaged FMI 3.0 FMU.
fn cycle3(spec: &FmuSpec, k: u64) -> Result<(), ToolError> {
    let fmu = Fmu3::load(&fmu_build::fmi3::fmu3_path(spec))?;
    {
        let raw = fmu.raw_functions()?;
        let resources = fmu.dir.join("resources").to_string_lossy().into_owned();
        let target = Target3::new(&raw, fmu_build::fmi3::description(spec), resources);
        let mut inst = fmu.instantiate(&format!("reload {k}"))?;
        inst.enter_initialization_mode(0.0, Some(1.0))?;
        inst.exit_initialization_mode()?;
        // SAFETY: a live Co-Simulation instance of this FMU.
        let bits = unsafe { target.drive(inst.raw_instance(), 0.0, 100) }?;
        if bits.is_empty() {
            return Err(ToolError::Failed("no outputs".into()));
        }
        let state = inst.get_state()?;
        inst.serialize(&state)?;
        inst.free_state(state)?;
        inst.terminate()?;
    } // fmi3FreeInstance
    still_loaded(spec.model_identifier(), fmu.unload()?)
}

/// The warm-up and `cycles` cycles of one FMU, with the RSS lines; whether it stayed
/// within `max_growth` KiB.
fn measure(
    id: &str,
    cycles: u64,
    max_growth: u64,
    cycle: impl Fn(u64) -> Result<(), ToolError>,
) -> Result<bool, ToolError> {
    println!("{id}_start {}", rss_kib());
    cycle(0)?;
    let warm = rss_kib();
    println!("{id}_warm {warm}");
    for k in 1..=cycles {
        cycle(k)?;
    }
    let end = rss_kib();
    println!("{id}_end {end}");
    if end > warm + max_growth {
        eprintln!(
            "reload: {cycles} load/unload cycles of {id} grew the RSS by {} KiB",
            end - warm
        );
        return Ok(false);
    }
    Ok(true)
}

fn run() -> Result<bool, ToolError> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cycles = arg(&args, "--cycles", 200)?;
    let max_growth = arg(&args, "--max-growth-kib", 1024)?;
    let mut ok = true;
    for spec in fmu_build::ALL {
        ok &= measure(spec.model_identifier(), cycles, max_growth, |k| {
            cycle(&spec, k)
        })?;
    }
    for spec in fmu_build::fmi3::ALL {
        let id = format!("fmi3_{}", spec.model_identifier());
        ok &= measure(&id, cycles, max_growth, |k| cycle3(&spec, k))?;
    }
    println!("cycles {cycles}");
    Ok(ok)
}

fn main() -> ExitCode {
    conformance::tools::exit_code("reload", run())
}
