//! Load and unload cycles of the packaged FMUs, as a master that loads the library
//! for every run does (fmpy's `simulate_fmu` in a parameter sweep), with the resident
//! set size sampled from /proc/self/statm (`fmu-build/tests/reload.rs`,
//! `scripts/memcheck.sh` under valgrind).
//!
//! `reload [--cycles N] [--max-growth-kib K]`
//!
//! For each FMU, one warm-up cycle and then N cycles (200) of: unzip, dlopen,
//! instantiate, set up, initialize, 100 steps of 1 ms with changing inputs, an FMU
//! state got, serialized and freed, terminate, free, dlclose; each cycle checks that
//! the library has left the process (`dlopen(RTLD_NOLOAD)` finds it no more).
//!
//! Prints `<id>_start`, `<id>_warm` and `<id>_end` lines with the RSS in KiB (before
//! the warm-up cycle, after it, after the N cycles) and fails (exit 1) when an FMU's
//! N cycles grew the RSS by more than K KiB (1024).

use conformance::adversary::Target;
use fmi2_host::Fmu;
use fmu_build::FmuSpec;
use std::process::ExitCode;

fn rss_kib() -> u64 {
    let statm = std::fs::read_to_string("/proc/self/statm").unwrap_or_default();
    let pages: u64 = statm
        .split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    // SAFETY: sysconf has no preconditions.
    let page = unsafe { libc::sysconf(libc::_SC_PAGESIZE) }.max(1) as u64;
    pages * page / 1024
}

fn arg(args: &[String], name: &str, default: u64) -> Result<u64, String> {
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(i) => args
            .get(i + 1)
            .and_then(|v| v.parse().ok())
            .ok_or_else(|| format!("{name} needs a number")),
    }
}

/// One load, run and unload of `spec`'s packaged FMU.
fn cycle(spec: &FmuSpec, k: u64) -> Result<(), String> {
    let fmu = Fmu::load(&fmu_build::fmu_path(spec)).map_err(|e| e.to_string())?;
    {
        let target = Target::new(&fmu.functions, spec, fmu.resource_uri());
        let mut inst = fmu.instantiate(&format!("reload {k}"), false)?;
        let e = |e: fmi2_host::CallError| e.to_string();
        inst.setup_experiment(0.0, Some(1.0)).map_err(e)?;
        inst.enter_initialization_mode().map_err(e)?;
        inst.exit_initialization_mode().map_err(e)?;
        // SAFETY: a live instance of this FMU.
        let bits = unsafe { target.drive(inst.component, 0.0, 100) }.map_err(|e| e.to_string())?;
        if bits.is_empty() {
            return Err("no outputs".into());
        }
        let f = &fmu.functions;
        let mut state = std::ptr::null_mut();
        let mut size = 0usize;
        // SAFETY: FMI calls on a live instance with valid pointers.
        unsafe {
            let ok = fmi2_export::ffi::Fmi2Status::Ok;
            if (f.fmi2GetFMUstate)(inst.component, &mut state) != ok
                || (f.fmi2SerializedFMUstateSize)(inst.component, state, &mut size) != ok
            {
                return Err("fmi2GetFMUstate failed".into());
            }
            let mut bytes = vec![0 as std::ffi::c_char; size];
            if (f.fmi2SerializeFMUstate)(inst.component, state, bytes.as_mut_ptr(), size) != ok
                || (f.fmi2FreeFMUstate)(inst.component, &mut state) != ok
            {
                return Err("serializing or freeing the FMU state failed".into());
            }
        }
        inst.terminate().map_err(e)?;
    } // fmi2FreeInstance
    if !fmu.unload()? {
        return Err(format!(
            "{}: the library is still loaded after dlclose",
            spec.model_identifier()
        ));
    }
    Ok(())
}

fn run() -> Result<bool, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let cycles = arg(&args, "--cycles", 200)?;
    let max_growth = arg(&args, "--max-growth-kib", 1024)?;
    let mut ok = true;
    for spec in fmu_build::ALL {
        let id = spec.model_identifier();
        println!("{id}_start {}", rss_kib());
        cycle(&spec, 0)?;
        let warm = rss_kib();
        println!("{id}_warm {warm}");
        for k in 1..=cycles {
            cycle(&spec, k)?;
        }
        let end = rss_kib();
        println!("{id}_end {end}");
        if end > warm + max_growth {
            eprintln!(
                "reload: {cycles} load/unload cycles of {id} grew the RSS by {} KiB",
                end - warm
            );
            ok = false;
        }
    }
    println!("cycles {cycles}");
    Ok(ok)
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("reload: {e}");
            ExitCode::from(2)
        }
    }
}
