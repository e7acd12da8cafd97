//! Loading a packaged FMI 2.0 FMU, an instance initialized for an experiment, the
//! search of what an error logged.

use fmi2_host::{Fmu, Instance};
use fmu_build::FmuSpec;

/// The packaged FMU of `spec` (built and packaged first, once per test process),
/// unzipped into a fresh folder (removed when the `Fmu` is dropped).
pub fn load(spec: &FmuSpec) -> Fmu {
    fmu_build::ensure_packaged();
    let path = fmu_build::fmu_path(spec);
    Fmu::load(&path).unwrap_or_else(|e| panic!("loading {}: {e}", path.display()))
}

/// A new instance `name` of `fmu` with the `parameters` (name, value) set, set up
/// from `start` without a stop time, initialized.
pub fn initialized<'a>(
    fmu: &'a Fmu,
    name: &str,
    start: f64,
    parameters: &[(&str, &str)],
) -> Instance<'a> {
    let mut c = fmu.instantiate(name, false).expect("instantiate");
    for (n, v) in parameters {
        c.set_by_name(n, v).unwrap_or_else(|e| panic!("{n}: {e}"));
    }
    c.setup_experiment(start, None).unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    c
}

/// One of the messages of `log` contains every one of `words`.
pub fn logged(log: &[String], words: &[&str]) -> bool {
    log.iter().any(|m| words.iter().all(|w| m.contains(w)))
}
