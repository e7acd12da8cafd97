//! The shared library of Puma560.fmu: the plant model behind the FMI 2.0 C ABI, for
//! Co-Simulation and Model Exchange.
fmi2_export::export_fmi2!(fmu_models::Puma560Fmu, model_exchange);
