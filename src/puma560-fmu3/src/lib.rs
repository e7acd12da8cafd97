//! The shared library of the FMI 3.0 Puma560.fmu: the plant model behind the FMI 3.0
//! C ABI, for Co-Simulation and Model Exchange.
fmi3_export::export_fmi3!(fmu_models::Puma560Fmu, model_exchange);
