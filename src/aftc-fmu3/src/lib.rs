//! The shared library of the FMI 3.0 Aftc.fmu: the controller model behind the FMI 3.0 C ABI.
fmi3_export::export_fmi3!(fmu_models::AftcFmu);
