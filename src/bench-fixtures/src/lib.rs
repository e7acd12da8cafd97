//! Benchmark fixtures: two [`fmi2_export::Model`]s with the interfaces of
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

use fmi2_export::state::{Reader, Writer};
use fmi2_export::{Logger, Model, ModelDefinition, ModelError, Start, Values, Variable};

/// Value references `[first, first + 1, first + 2]` of a per-joint vector.
const fn joints(first: u32) -> [u32; 3] {
    [first, first + 1, first + 2]
}

/// The three scalars `name[1..3]`.
fn per_joint(name: &str, vr: [u32; 3], make: impl Fn(String, u32) -> Variable) -> Vec<Variable> {
    (0..3)
        .map(|i| make(format!("{name}[{}]", i + 1), vr[i]))
        .collect()
}

fn names(name: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{name}[{i}]")).collect()
}

fn read3(values: &Values, vr: [u32; 3]) -> [f64; 3] {
    values.real3(vr)
}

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

/// Value references of [`TrivialPlant`] (those of Puma560.fmu).
pub mod plant_vr {
    use super::joints;
    pub const TAU: [u32; 3] = joints(0);
    pub const Q: [u32; 3] = joints(3);
    pub const QD: [u32; 3] = joints(6);
    pub const QDD: [u32; 3] = joints(9);
    pub const TAU_ACTUAL: [u32; 3] = joints(12);
}

/// The plant's interface, with `q'' = tau` integrated by one Euler step per step.
#[derive(Clone, Debug, Default)]
pub struct TrivialPlant {
    q: [f64; 3],
    qd: [f64; 3],
}

/// The initial angle of every joint, so that the fixture loop has something to do.
pub const Q0: f64 = 0.1;

impl Model for TrivialPlant {
    /// The step reads only the state and the input.
    const STEP_USES_OUTPUTS: bool = false;

    fn definition() -> ModelDefinition {
        use plant_vr::*;
        let none: [&str; 0] = [];
        let mut v = Vec::new();
        v.extend(per_joint("tau", TAU, |n, r| {
            Variable::real(n, r)
                .input(Start::Real(0.0))
                .describe("torque")
        }));
        v.extend(per_joint("q", Q, |n, r| {
            Variable::real(n, r).output(none).describe("angle")
        }));
        v.extend(per_joint("qd", QD, |n, r| {
            Variable::real(n, r).output(none).describe("velocity")
        }));
        v.extend(per_joint("qdd", QDD, |n, r| {
            Variable::real(n, r)
                .output(names("tau"))
                .describe("acceleration (= tau)")
        }));
        v.extend(per_joint("tau_actual", TAU_ACTUAL, |n, r| {
            Variable::real(n, r)
                .output(names("tau"))
                .describe("delivered torque (= tau)")
        }));
        definition("TrivialPlant", "the plant's interface, q'' = tau", v)
    }

    fn new() -> Self {
        TrivialPlant::default()
    }

    fn initialize(
        &mut self,
        _start: f64,
        _values: &Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        self.q = [Q0; 3];
        self.qd = [0.0; 3];
        Ok(())
    }

    fn calculate_outputs(
        &mut self,
        _group: usize,
        _time: f64,
        values: &mut Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let tau = read3(values, plant_vr::TAU);
        values.set_real3(plant_vr::Q, self.q);
        values.set_real3(plant_vr::QD, self.qd);
        values.set_real3(plant_vr::QDD, tau);
        values.set_real3(plant_vr::TAU_ACTUAL, tau);
        Ok(())
    }

    fn do_step(
        &mut self,
        _time: f64,
        step: f64,
        values: &Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let tau = read3(values, plant_vr::TAU);
        for ((q, qd), tau) in self.q.iter_mut().zip(&mut self.qd).zip(tau) {
            *q += step * *qd;
            *qd += step * tau;
        }
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        w.f64s(&self.q);
        w.f64s(&self.qd);
    }

    fn load_state(&mut self, input: &mut Reader<'_>) -> Result<(), String> {
        input.f64_into(&mut self.q)?;
        input.f64_into(&mut self.qd)
    }
}

/// Value references of [`TrivialController`] (those of Aftc.fmu).
pub mod controller_vr {
    use super::joints;
    pub const Q: [u32; 3] = joints(0);
    pub const QD: [u32; 3] = joints(3);
    pub const Q_REF: [u32; 3] = joints(6);
    pub const QD_REF: [u32; 3] = joints(9);
    pub const QDD_REF: [u32; 3] = joints(12);
    pub const TAU: [u32; 3] = joints(15);
    pub const RESIDUAL: [u32; 3] = joints(18);
    pub const FAULT_ESTIMATE: [u32; 3] = joints(21);
    pub const ERROR: [u32; 3] = joints(24);
    pub const SLIDING: [u32; 3] = joints(27);
    /// Booleans.
    pub const FAULT_DETECTED: [u32; 3] = joints(0);
}

/// The controller's interface, with the PD law `tau = qdd_ref - e - 2 de/dt`.
#[derive(Clone, Debug, Default)]
pub struct TrivialController {
    steps: u64,
}

impl Model for TrivialController {
    fn definition() -> ModelDefinition {
        use controller_vr::*;
        let mut v = Vec::new();
        for (name, vr) in [
            ("q", Q),
            ("qd", QD),
            ("q_ref", Q_REF),
            ("qd_ref", QD_REF),
            ("qdd_ref", QDD_REF),
        ] {
            v.extend(per_joint(name, vr, |n, r| {
                Variable::real(n, r).input(Start::Real(0.0)).describe(name)
            }));
        }
        let all: Vec<String> = ["q", "qd", "q_ref", "qd_ref", "qdd_ref"]
            .iter()
            .flat_map(|n| names(n))
            .collect();
        for (name, vr) in [
            ("tau", TAU),
            ("residual", RESIDUAL),
            ("fault_estimate", FAULT_ESTIMATE),
            ("error", ERROR),
            ("sliding", SLIDING),
        ] {
            v.extend(per_joint(name, vr, |n, r| {
                Variable::real(n, r).output(all.clone()).describe(name)
            }));
        }
        v.extend(per_joint("fault_detected", FAULT_DETECTED, |n, r| {
            Variable::boolean(n, r)
                .output(all.clone())
                .describe("always false")
        }));
        definition(
            "TrivialController",
            "the controller's interface, tau = qdd_ref - e - 2 de/dt",
            v,
        )
    }

    fn new() -> Self {
        TrivialController::default()
    }

    fn initialize(
        &mut self,
        _start: f64,
        _values: &Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        self.steps = 0;
        Ok(())
    }

    fn calculate_outputs(
        &mut self,
        _group: usize,
        _time: f64,
        values: &mut Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        use controller_vr::*;
        let (q, qd) = (read3(values, Q), read3(values, QD));
        let (q_ref, qd_ref, qdd_ref) = (
            read3(values, Q_REF),
            read3(values, QD_REF),
            read3(values, QDD_REF),
        );
        let e: [f64; 3] = std::array::from_fn(|i| q[i] - q_ref[i]);
        let tau: [f64; 3] = std::array::from_fn(|i| qdd_ref[i] - e[i] - 2.0 * (qd[i] - qd_ref[i]));
        values.set_real3(TAU, tau);
        values.set_real3(RESIDUAL, [0.0; 3]);
        values.set_real3(FAULT_ESTIMATE, [0.0; 3]);
        values.set_real3(ERROR, e);
        values.set_real3(SLIDING, e);
        for vr in FAULT_DETECTED {
            values.set_boolean(vr, false);
        }
        Ok(())
    }

    fn do_step(
        &mut self,
        _time: f64,
        _step: f64,
        _values: &Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        self.steps += 1;
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        Writer(out).u64(self.steps);
    }

    fn load_state(&mut self, input: &mut Reader<'_>) -> Result<(), String> {
        self.steps = input.u64()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_export::instance::{Instance, Status};
    use fmi2_export::Description;

    fn leak<M: Model>() -> &'static Description {
        Box::leak(Box::new(
            Description::new(M::definition()).expect("valid definition"),
        ))
    }

    #[test]
    fn the_fixture_loop_runs_and_decays() {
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
        let y_vr = [3, 4, 5, 6, 7, 8];
        let u_vr: Vec<u32> = (15..30).collect();
        for k in 0..30_000 {
            let t = k as f64 * 1e-3;
            assert_eq!(plant.get_real(&y_vr, &mut y), Status::Ok);
            assert_eq!(ctrl.set_real(&[0, 1, 2, 3, 4, 5], &y), Status::Ok);
            assert_eq!(ctrl.get_real(&u_vr, &mut u), Status::Ok);
            assert_eq!(plant.set_real(&plant_vr::TAU, &u[..3]), Status::Ok);
            assert_eq!(plant.do_step(t, 1e-3), Status::Ok);
            assert_eq!(ctrl.do_step(t, 1e-3), Status::Ok);
        }
        assert!(y.iter().all(|x| x.abs() < 1e-9), "{y:?}");
    }
}
