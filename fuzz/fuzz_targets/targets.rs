//! Both models, called in-process (so that the instrumentation sees the layer).

use fmu_build::adversary::Target;
use fmu_build::inprocess::functions;
use fmu_models::{AftcFmu, Puma560Fmu};
use std::sync::OnceLock;

pub fn targets() -> &'static [Target<'static>; 2] {
    static TARGETS: OnceLock<[Target<'static>; 2]> = OnceLock::new();
    TARGETS.get_or_init(|| {
        let puma = Box::leak(Box::new(functions::<Puma560Fmu>()));
        let aftc = Box::leak(Box::new(functions::<AftcFmu>()));
        // The resource location is only checked for its form.
        let uri = || "file:///fuzz/resources".to_string();
        [
            Target::new(puma, &fmu_build::PUMA560, uri()),
            Target::new(aftc, &fmu_build::AFTC, uri()),
        ]
    })
}
