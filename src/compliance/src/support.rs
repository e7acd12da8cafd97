//! Loading a packaged FMI 2.0 FMU, an instance initialized for an experiment, the
//! search of what an error logged, the names a binary exports.

use fmi2_host::{Fmu, Instance};
use fmu_build::FmuSpec;
use std::collections::BTreeMap;
use std::path::Path;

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

/// The standard output of `tool` (binutils) run with `args`, which must succeed.
pub fn tool_output(tool: &str, args: &[&str]) -> String {
    let out = std::process::Command::new(tool)
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot run {tool} (binutils): {e}"));
    assert!(
        out.status.success(),
        "{tool} {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("UTF-8 output")
}

/// The names the shared library `so` exports that a linker can bind (functions and
/// data), each with its `nm` kind (`T`: a function in the text section):
/// `nm -D --defined-only` without the absolute symbols, which are symbol-version
/// markers.
pub fn exported_symbols(so: &Path) -> BTreeMap<String, String> {
    let so = so.to_str().expect("a UTF-8 path");
    let symbols = tool_output("nm", &["-D", "--defined-only", so]);
    symbols
        .lines()
        .filter_map(|l| {
            let mut fields = l.split_whitespace();
            let (_addr, kind, name) = (fields.next()?, fields.next()?, fields.next()?);
            (!matches!(kind, "A" | "a")).then(|| (name.to_string(), kind.to_string()))
        })
        .collect()
}
