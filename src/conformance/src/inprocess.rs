//! The FMI 2.0 functions of a model linked into this process, as a [`Functions`]
//! table: the same entry points that `export_fmi2!` stamps out in the FMUs' shared
//! libraries (`fmi2_export::fmi2_in_process!`), without the dlopen.
//!
//! The fuzz targets use it, so that the code they exercise is built with their
//! coverage instrumentation; everything else goes through the packaged FMUs.

use crate::adversary::Target;
use fmi2_export::{Description, Model};
use fmi2_host::Functions;
use fmu_models::{AftcFmu, Puma560Fmu};
use std::sync::OnceLock;

fmi2_export::fmi2_in_process!(mod puma560_fmu = Puma560Fmu);
fmi2_export::fmi2_in_process!(mod aftc_fmu = AftcFmu);

/// A model with its description built once per process and its entry points, as in
/// its cdylib.
pub trait Exported: Model {
    fn description() -> &'static Description;
    fn functions() -> Functions;
}

impl Exported for Puma560Fmu {
    fn description() -> &'static Description {
        puma560_fmu::description()
    }
    fn functions() -> Functions {
        puma560_fmu::functions()
    }
}

impl Exported for AftcFmu {
    fn description() -> &'static Description {
        aftc_fmu::description()
    }
    fn functions() -> Functions {
        aftc_fmu::functions()
    }
}

/// A new description of `M` (a [`Target`] owns its own).
fn described<M: Model>() -> Description {
    Description::new(M::definition()).expect("the model definitions are valid")
}

/// The function table of `M` in this process.
pub fn functions<M: Exported>() -> Functions {
    M::functions()
}

/// Both models, called in-process (so that the fuzzers' instrumentation sees the
/// layer), as [`Target`]s of the adversarial driver; built once per process.
pub fn targets() -> &'static [Target<'static>; 2] {
    static TARGETS: OnceLock<[Target<'static>; 2]> = OnceLock::new();
    TARGETS.get_or_init(|| {
        let puma = Box::leak(Box::new(functions::<Puma560Fmu>()));
        let aftc = Box::leak(Box::new(functions::<AftcFmu>()));
        // The resource location is only checked for its form.
        let uri = || "file:///fuzz/resources".to_string();
        [
            Target::new(puma, described::<Puma560Fmu>(), uri()),
            Target::new(aftc, described::<AftcFmu>(), uri()),
        ]
    })
}
