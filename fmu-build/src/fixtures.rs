//! The benchmark fixtures: `TrivialPlant.fmu` and `TrivialController.fmu`, the
//! interfaces of Puma560.fmu and Aftc.fmu with no physics (crate `bench-fixtures`),
//! built from the same FMI layer and packaged like the real FMUs into
//! `target/fmu/fixtures/`. `scripts/bench_fmpy.py` drives them to measure what an
//! importer costs by itself.

use crate::FmuSpec;
use std::path::PathBuf;

pub const TRIVIAL_PLANT: FmuSpec = FmuSpec::co_simulation::<bench_fixtures::TrivialPlant>(
    "bench-fixture-plant-fmu",
    "libbench_fixture_plant_fmu.so",
);

pub const TRIVIAL_CONTROLLER: FmuSpec = FmuSpec::co_simulation::<bench_fixtures::TrivialController>(
    "bench-fixture-controller-fmu",
    "libbench_fixture_controller_fmu.so",
);

pub const ALL: [FmuSpec; 2] = [TRIVIAL_PLANT, TRIVIAL_CONTROLLER];

/// Where the fixtures go: `target/fmu/fixtures/`.
pub fn fixtures_dir() -> PathBuf {
    crate::fmu_dir().join("fixtures")
}

/// The packaged fixture of `spec`.
pub fn fixture_path(spec: &FmuSpec) -> PathBuf {
    fixtures_dir().join(format!("{}.fmu", spec.model_identifier()))
}

/// Builds the fixtures' cdylibs (release) and packages them; returns their paths.
pub fn build_fixtures() -> Result<Vec<PathBuf>, crate::BuildError> {
    crate::build_libraries(&ALL)?;
    let dir = fixtures_dir();
    ALL.iter()
        .map(|spec| crate::package_into(spec, &dir))
        .collect()
}
