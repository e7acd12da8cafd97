//! Benchmark fixtures: two [`fmi_model::Model`]s with the interfaces of
//! Puma560.fmu and Aftc.fmu (the same variable names, value references, inputs and
//! outputs) and next to no computation, so that an importer driving them measures
//! its own cost and the FMI layer's, not the physics or the control law.
//!
//! - [`TrivialPlant`]: inputs `tau[1..3]`; outputs `q`, `qd`, `qdd`, `tau_actual`
//!   (three each); a double integrator `q'' = tau` by one explicit Euler step per
//!   communication step.
//! - [`TrivialController`]: inputs `q`, `qd`, `q_ref`, `qd_ref`, `qdd_ref`; outputs
//!   `tau`, `residual`, `fault_estimate`, `error`, `sliding` (Reals) and
//!   `fault_detected` (Booleans); a PD law `tau = qdd_ref - e - 2 de/dt`, which
//!   keeps the fixture loop bounded.
//!
//! The cdylibs `plant-fmu` and `controller-fmu` export them; `cargo run --release
//! -p fmu-build --bin package-fixtures` packages them into target/fmu/fixtures/.

/// `definition` and `new` of a fixture, in its `impl Model`: its identifier and
/// description with the variables of its `model_variables!` struct, and a model
/// before initialization its `Default`.
macro_rules! fixture_identity {
    ($variables:ty, $identifier:literal, $description:literal) => {
        fn definition() -> ModelDefinition {
            let (variables, _) = <$variables>::declarations();
            crate::definition($identifier, $description, variables)
        }

        fn new() -> Self {
            Self::default()
        }
    };
}

pub mod controller;
pub mod plant;

pub use controller::TrivialController;
pub use plant::{TrivialPlant, Q0};

use fmi_model::{ModelDefinition, Variable};

fn definition(
    model_identifier: &'static str,
    description: &'static str,
    variables: Vec<Variable>,
) -> ModelDefinition {
    ModelDefinition {
        model_identifier,
        model_name: model_identifier,
        description,
        author: "puma560-ftc-fmu contributors",
        version: env!("CARGO_PKG_VERSION"),
        copyright: "Copyright the puma560-ftc-fmu contributors",
        license: "MIT OR Apache-2.0",
        default_experiment: Some((0.0, 30.0, 1e-3)),
        units: Vec::new(),
        enumerations: Vec::new(),
        variables,
        documentation_html: format!(
            "<p>Benchmark fixture: {description}. It has the inputs and outputs of the project's FMU \
             and no physics; it exists to measure what an importer and the FMI layer cost.</p>"
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::instance::{Instance, Status};
    use fmi2_export::{Description, Logger, Model, Var};

    fn leak<M: Model>() -> &'static Description {
        Box::leak(Box::new(
            Description::new(M::definition()).expect("valid definition"),
        ))
    }

    fn refs<K, const N: usize>(handles: [Var<K>; N]) -> Vec<u32> {
        handles.iter().map(|h| h.value_reference()).collect()
    }

    #[test]
    fn the_fixture_loop_runs_and_decays() {
        let (p, c) = (plant::V, controller::V);
        let mut plant = Instance::<TrivialPlant>::new(leak::<TrivialPlant>(), Logger::silent());
        let mut ctrl =
            Instance::<TrivialController>::new(leak::<TrivialController>(), Logger::silent());
        for s in [
            plant.setup_experiment(None, 0.0, Some(30.0)),
            plant.enter_initialization_mode(),
            plant.exit_initialization_mode(),
            ctrl.setup_experiment(None, 0.0, Some(30.0)),
            ctrl.enter_initialization_mode(),
            ctrl.exit_initialization_mode(),
        ] {
            assert_eq!(s, Status::Ok);
        }
        let (mut y, mut u) = ([0.0; 6], [0.0; 15]);
        let y_vr = [refs(p.q), refs(p.qd)].concat();
        let meas_vr = [refs(c.q), refs(c.qd)].concat();
        let u_vr = [c.tau, c.residual, c.fault_estimate, c.error, c.sliding]
            .map(refs)
            .concat();
        for k in 0..30_000 {
            let t = k as f64 * 1e-3;
            assert_eq!(plant.get_real(&y_vr, &mut y), Status::Ok);
            assert_eq!(ctrl.set_real(&meas_vr, &y), Status::Ok);
            assert_eq!(ctrl.get_real(&u_vr, &mut u), Status::Ok);
            assert_eq!(plant.set_real(&refs(p.tau), &u[..3]), Status::Ok);
            assert_eq!(plant.do_step(t, 1e-3), Status::Ok);
            assert_eq!(ctrl.do_step(t, 1e-3), Status::Ok);
        }
        assert!(y.iter().all(|x| x.abs() < 1e-9), "{y:?}");
    }
}
