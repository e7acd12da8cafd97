//! The shared library of Aftc.fmu: the controller model behind the FMI 2.0 C ABI.
fmi2_export::export_fmi2!(fmu_models::AftcFmu);
