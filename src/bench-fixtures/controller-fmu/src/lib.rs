//! TrivialController.fmu (benchmark fixture): the controller's interface with no control law.
fmi2_export::export_fmi2!(bench_fixtures::TrivialController);
