//! What the models add to the standard's rules for a step, the same through both
//! versions' C ABI (they share the layer's time checks): the smallest step of each
//! model, and the plant's limit of RK4 substeps per step; and what another FMU gives
//! a target to pass where its own is expected ([`Foreign`]).

use super::entropy::{communication_point, step_size};
use super::report::{Expect, COMPUTE, ERROR, OK};
use super::Entropy;

/// The arguments of a step: the communication point and the step size.
#[derive(Clone, Copy, Debug)]
pub struct Step {
    pub point: f64,
    pub h: f64,
}

impl Step {
    /// A step from model time `time`: legal in a `sequence` call (and half the
    /// others), hostile otherwise.
    pub fn pick(e: &mut impl Entropy, time: f64, sequence: bool) -> Step {
        let legal = sequence || e.chance(50);
        let h = step_size(e, legal);
        let point = communication_point(e, time, legal, !sequence);
        Step { point, h }
    }

    /// After the step was taken: the time reached, and whether the model's numbers
    /// are out of range now (after a step far outside the models' range).
    pub fn taken(&self) -> (f64, bool) {
        (self.point + self.h, !(1e-9..=1.0).contains(&self.h))
    }
}

#[derive(Clone, Copy, Debug)]
pub struct StepRules {
    /// Puma560: the largest number of RK4 substeps one step may take, and the
    /// start value of `max_step`; a step that needs more is refused (Error).
    pub substep_limit: Option<(usize, f64)>,
    /// The model's smallest step (`Model::MIN_STEP`): a shorter one is refused.
    pub min_step: f64,
}

impl StepRules {
    /// The rules of the model `model_identifier` (none for a model of another name).
    pub fn of(model_identifier: &str) -> Self {
        use fmi2_export::Model;
        StepRules {
            substep_limit: (model_identifier == "Puma560")
                .then_some((fmu_models::puma::MAX_SUBSTEPS, 1e-3)),
            min_step: match model_identifier {
                "Puma560" => fmu_models::Puma560Fmu::MIN_STEP,
                "Aftc" => fmu_models::AftcFmu::MIN_STEP,
                _ => 0.0,
            },
        }
    }

    /// What a step from `point` by `h` must return in a state that allows steps,
    /// the model at `(time, start time, stop time)`: refused (bad arguments, or more
    /// substeps than the plant takes, unless its parameters are hostile), computed
    /// (hostile numbers, a step far outside the models' range, extreme times), or OK.
    pub fn step(
        &self,
        Step { point, h }: Step,
        (time, start, stop): (f64, f64, Option<f64>),
        hostile: bool,
        extreme: bool,
    ) -> Expect {
        use fmi2_export::time::{ends_after, point_tolerance};
        // The layer's time rules: a few ulps of the time plus the rounding of h; the
        // step must advance the time by at least the model's smallest step.
        let args_ok = point.is_finite()
            && h.is_finite()
            && h > 0.0
            && (point - time).abs() <= point_tolerance(time, point, start, h)
            && point + h != point
            && point + h - point >= self.min_step
            && !matches!(stop, Some(stop) if ends_after(point, h, start, stop));
        let too_many = self
            .substep_limit
            .is_some_and(|(limit, max_step)| puma560::substep_count(h, max_step) > limit);
        if !args_ok || too_many && !hostile {
            ERROR
        } else if hostile || !(1e-9..=1.0).contains(&h) || extreme {
            Expect::OneOf(COMPUTE)
        } else {
            OK
        }
    }
}

/// What another FMU gives the driver to pass where this FMU's own is expected: a
/// state it made, one of its states serialized, its GUID or instantiation token.
/// The FMU must refuse all three.
#[derive(Clone, Debug)]
pub struct Foreign {
    pub state: *mut std::ffi::c_void,
    pub bytes: Vec<u8>,
    pub identity: String,
}

// SAFETY: the pointer is never dereferenced here: it is only handed to the FMU's
// functions (which must refuse it). Runs from several threads each make their own
// instances.
unsafe impl Send for Foreign {}
// SAFETY: as above.
unsafe impl Sync for Foreign {}

impl Default for Foreign {
    /// Nothing foreign yet: a null state, no bytes, a GUID no FMU has.
    fn default() -> Self {
        Foreign {
            state: std::ptr::null_mut(),
            bytes: Vec::new(),
            identity: "{00000000-0000-0000-0000-000000000000}".into(),
        }
    }
}
