//! Output groups, tuning and final values in the layer, on a toy model with two
//! groups: `x` (the state, no input) and `y = x + k u` (the input `u` and the tunable
//! gain `k`, which must stay below 10), counting the computations of each group.

use fmi2_export::instance::{FmuState, Instance, Status};
use fmi2_export::{
    Description, Logger, Model, ModelDefinition, ModelError, Start, Values, Variable,
};
mod support;

use std::sync::atomic::{AtomicUsize, Ordering};

/// Computations per group.
static COMPUTED: [AtomicUsize; 2] = [AtomicUsize::new(0), AtomicUsize::new(0)];

const U: u32 = 0;
const X: u32 = 1;
const Y: u32 = 2;
const K: u32 = 3;

#[derive(Clone)]
struct Toy {
    x: f64,
    k: f64,
}

impl Model for Toy {
    const STEP_USES_OUTPUTS: bool = false;

    fn definition() -> ModelDefinition {
        support::toy_definition(
            "Toy",
            vec![
                Variable::real("u", U)
                    .input(Start::Real(0.0))
                    .describe("input"),
                Variable::real("x", X)
                    .output(Vec::<String>::new())
                    .in_group(0)
                    .describe("state"),
                Variable::real("y", Y)
                    .output(["u", "k"])
                    .in_group(1)
                    .describe("x + k u; fails for |u| > 1e6"),
                Variable::real("k", K)
                    .parameter(Start::Real(1.0))
                    .tunable()
                    .describe("gain below 10"),
            ],
        )
    }
    fn new() -> Self {
        Toy { x: 0.0, k: 1.0 }
    }
    fn initialize(&mut self, _t: f64, v: &Values, _log: &Logger) -> Result<(), ModelError> {
        self.x = 0.0;
        self.tune(0.0, v, _log)
    }
    fn calculate_outputs(
        &mut self,
        group: usize,
        _t: f64,
        v: &mut Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        COMPUTED[group].fetch_add(1, Ordering::Relaxed);
        if group == 0 {
            v.set_real(X, self.x);
        } else {
            if v.real(U).abs() > 1e6 {
                return Err(ModelError::discard("u too large"));
            }
            v.set_real(Y, self.x + self.k * v.real(U));
        }
        Ok(())
    }
    fn tune(&mut self, _t: f64, v: &Values, _log: &Logger) -> Result<(), ModelError> {
        let k = v.real(K);
        if k >= 10.0 {
            return Err(ModelError::error(format!("k = {k} must stay below 10")));
        }
        self.k = k;
        Ok(())
    }
    fn do_step(&mut self, _t: f64, h: f64, v: &Values, _log: &Logger) -> Result<(), ModelError> {
        self.x += self.k * v.real(U) * h;
        Ok(())
    }
    support::x_is_the_state!();
}

fn counts() -> [usize; 2] {
    [0, 1].map(|g| COMPUTED[g].load(Ordering::Relaxed))
}

fn get(i: &mut Instance<Toy>, vr: u32) -> (Status, f64) {
    let mut y = [f64::NAN];
    let s = i.get_real(&[vr], &mut y);
    (s, y[0])
}

/// One test, so that the counters see one instance at a time.
#[test]
fn groups_are_computed_when_read_and_tunings_are_checked() {
    let d: &'static Description = Box::leak(Box::new(Description::new(Toy::definition()).unwrap()));
    let mut i = Instance::<Toy>::new(d, Logger::silent());
    assert_eq!(i.setup_experiment(None, 0.0, None), Status::Ok);
    assert_eq!(i.enter_initialization_mode(), Status::Ok);
    assert_eq!(i.exit_initialization_mode(), Status::Ok);
    let c0 = counts();

    // Reading x computes its group only; reading it again computes nothing.
    assert_eq!(get(&mut i, X), (Status::Ok, 0.0));
    assert_eq!(get(&mut i, X), (Status::Ok, 0.0));
    assert_eq!(counts(), [c0[0] + 1, c0[1]]);
    // Setting u makes y stale, not x.
    assert_eq!(i.set_real(&[U], &[2.0]), Status::Ok);
    assert_eq!(get(&mut i, X), (Status::Ok, 0.0));
    assert_eq!(counts(), [c0[0] + 1, c0[1]]);
    assert_eq!(get(&mut i, Y), (Status::Ok, 2.0));
    assert_eq!(counts(), [c0[0] + 1, c0[1] + 1]);

    // A u the model cannot take: y refuses (discard), x reads, the instance stays usable.
    assert_eq!(i.set_real(&[U], &[1e9]), Status::Ok);
    assert_eq!(get(&mut i, Y).0, Status::Discard);
    assert_eq!(get(&mut i, X), (Status::Ok, 0.0));
    assert_eq!(i.state(), FmuState::StepComplete);
    assert_eq!(i.set_real(&[U], &[2.0]), Status::Ok);

    // A step with nothing read before it: no output computed for it.
    let c1 = counts();
    assert_eq!(i.do_step(0.0, 0.5), Status::Ok);
    assert_eq!(counts(), c1);

    // Tuning k: valid takes effect now (y of the current x and u), invalid is refused
    // with the old value kept and the instance still in step complete.
    assert_eq!(i.set_real(&[K], &[3.0]), Status::Ok);
    assert_eq!(get(&mut i, Y), (Status::Ok, 1.0 + 3.0 * 2.0));
    assert_eq!(i.set_real(&[K], &[12.0]), Status::Error);
    assert_eq!(i.state(), FmuState::StepComplete);
    assert_eq!(get(&mut i, K), (Status::Ok, 3.0));
    assert_eq!(get(&mut i, Y), (Status::Ok, 7.0));
    // A refused tuning that also sets u: nothing of the call is kept.
    assert_eq!(i.set_real(&[U, K], &[5.0, 11.0]), Status::Error);
    assert_eq!(get(&mut i, U), (Status::Ok, 2.0));
    assert_eq!(i.do_step(0.5, 0.5), Status::Ok); // x = 1 + 3 * 2 * 0.5 = 4

    // Final values: terminate with both groups stale; they read as before terminate.
    assert_eq!(i.terminate(), Status::Ok);
    assert_eq!(get(&mut i, X), (Status::Ok, 4.0));
    assert_eq!(get(&mut i, Y), (Status::Ok, 10.0));
}
