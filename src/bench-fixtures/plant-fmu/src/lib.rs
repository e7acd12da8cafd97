//! TrivialPlant.fmu (benchmark fixture): the plant's interface with no physics.
fmi2_export::export_fmi2!(bench_fixtures::TrivialPlant);
