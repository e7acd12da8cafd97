//! `Model::STEP_USES_OUTPUTS`: a model whose step needs no outputs is not asked for
//! them before a step, and its outputs are still those of the current inputs and
//! time whenever they are read.

use fmi2_export::instance::{Instance, Status};
use fmi2_export::{
    Description, Logger, Model, ModelDefinition, ModelError, Start, Values, Variable,
};
mod support;

use std::sync::atomic::{AtomicUsize, Ordering};

/// Calls of calculate_outputs, per value of STEP_USES_OUTPUTS.
static COMPUTED: [AtomicUsize; 2] = [AtomicUsize::new(0), AtomicUsize::new(0)];

/// x' = u, with y = x + u as the output (so y depends on u directly).
#[derive(Clone)]
struct Integrator<const USES: bool> {
    x: f64,
}

impl<const USES: bool> Model for Integrator<USES> {
    const STEP_USES_OUTPUTS: bool = USES;

    fn definition() -> ModelDefinition {
        support::toy_definition(
            "Integrator",
            vec![
                Variable::real("u", 0)
                    .input(Start::Real(0.0))
                    .describe("input"),
                Variable::real("y", 1).output(["u"]).describe("x + u"),
            ],
        )
    }
    fn new() -> Self {
        Integrator { x: 0.0 }
    }
    fn initialize(&mut self, _t: f64, _v: &Values, _log: &Logger) -> Result<(), ModelError> {
        self.x = 0.0;
        Ok(())
    }
    fn calculate_outputs(
        &mut self,
        _group: usize,
        _t: f64,
        v: &mut Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        COMPUTED[USES as usize].fetch_add(1, Ordering::Relaxed);
        v.set_real(1, self.x + v.real(0));
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64, v: &Values, _log: &Logger) -> Result<(), ModelError> {
        self.x += v.real(0) * h;
        Ok(())
    }
    support::x_is_the_state!();
}

/// Initializes, then runs `steps` of: read y, set u = 1, step; then reads y once
/// more. Returns the values read and how often the outputs were computed.
fn run<const USES: bool>(steps: usize) -> (Vec<f64>, usize) {
    let d: &'static Description = Box::leak(Box::new(
        Description::new(Integrator::<USES>::definition()).unwrap(),
    ));
    let mut i = Instance::<Integrator<USES>>::new(d, Logger::silent());
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let before = COMPUTED[USES as usize].load(Ordering::Relaxed);
    let mut ys = Vec::new();
    let mut y = [0.0];
    for k in 0..steps {
        assert_eq!(i.get_real(&[1], &mut y), Status::Ok);
        ys.push(y[0]);
        assert_eq!(i.set_real(&[0], &[1.0]), Status::Ok);
        assert_eq!(i.do_step(k as f64 * 0.5, 0.5), Status::Ok);
    }
    assert_eq!(i.get_real(&[1], &mut y), Status::Ok);
    ys.push(y[0]);
    // After the input is set, y of the new input is read without a step too.
    assert_eq!(i.set_real(&[0], &[2.0]), Status::Ok);
    assert_eq!(i.get_real(&[1], &mut y), Status::Ok);
    ys.push(y[0]);
    (ys, COMPUTED[USES as usize].load(Ordering::Relaxed) - before)
}

#[test]
fn a_step_that_needs_no_outputs_does_not_compute_them() {
    let (with, computed_with) = run::<true>(4);
    let (without, computed_without) = run::<false>(4);
    // The same values either way: y = x + u, x = 0.5 per step with u = 1.
    assert_eq!(with, without);
    assert_eq!(without, vec![0.0, 1.5, 2.0, 2.5, 3.0, 4.0]);
    // Leaving initialization computes nothing; each read follows a change and
    // computes once (6); a step computes them first only when the model uses them
    // (4 more).
    assert_eq!(computed_without, 6);
    assert_eq!(computed_with, 10);
}
