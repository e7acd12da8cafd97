//! The model trait the layers drive, and how a model refuses a call.

use crate::definition::ModelDefinition;
use crate::handles::InvalidItem;
use crate::logger::Logger;
use crate::state::Reader;
use crate::variables::Values;

/// Status a model returns when a call cannot be completed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Failure {
    /// The step (or computation) cannot be done, but the instance is still usable
    /// (restore a state, reset or terminate): `fmi2Discard`.
    Discard,
    /// The instance cannot go on: `fmi2Error`.
    Error,
}

/// A model's refusal, with the message that tells the user what was wrong.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelError {
    pub failure: Failure,
    pub message: String,
}

impl ModelError {
    pub fn error(message: impl Into<String>) -> Self {
        ModelError {
            failure: Failure::Error,
            message: message.into(),
        }
    }
    pub fn discard(message: impl Into<String>) -> Self {
        ModelError {
            failure: Failure::Discard,
            message: message.into(),
        }
    }
}

impl From<InvalidItem> for ModelError {
    fn from(e: InvalidItem) -> Self {
        ModelError::error(e.to_string())
    }
}

/// A Co-Simulation model. The layer owns the values of all variables (in
/// [`Values`], indexed by value reference, initialized from the start values) and
/// guarantees the calling sequence; the model only computes.
pub trait Model: Clone + Send + Sized + 'static {
    /// Whether [`Model::do_step`] relies on [`Model::calculate_outputs`] having run
    /// for the current inputs and time (it reads outputs from `values`, or state that
    /// `calculate_outputs` prepares). When true, the layer brings every output group
    /// up to date before every step. A model whose step reads only its own state and
    /// the inputs sets it to false: an input set after the outputs were read (the
    /// torque of a plant in a closed loop) then costs no output computation nobody
    /// reads before the step; the outputs are computed when next read.
    const STEP_USES_OUTPUTS: bool = true;

    /// The smallest time a step may advance, as the FMU's time sees it
    /// (`(point + step) - point` in double precision). A sampled model whose update
    /// divides by the time elapsed since its last sample declares where that
    /// arithmetic stops being meaningful; a shorter step is refused with fmi2Error and
    /// a message before the model sees it. A step that does not advance the time at
    /// all (`point + step == point`) is refused whatever the model.
    const MIN_STEP: f64 = 0.0;

    /// The model's identity and variables; called once per process and cached.
    fn definition() -> ModelDefinition;

    /// A model before initialization.
    fn new() -> Self;

    /// Reads the parameters and sets the initial state at `start_time`. Called when
    /// initialization mode is left, and before outputs are read during it, so it must
    /// be idempotent. Invalid parameters are refused here with a message naming them.
    fn initialize(
        &mut self,
        start_time: f64,
        values: &Values,
        log: &Logger,
    ) -> Result<(), ModelError>;

    /// Computes the outputs of output group `group` ([`Variable::in_group`]) at `time`
    /// from the current state and inputs, and writes them (only them) to `values`.
    ///
    /// The layer keeps one "stale" bit per group: a step makes every group stale, a
    /// set makes stale the groups with an output that declares the variable set among
    /// its dependencies. A read computes only the stale groups of the variables read,
    /// so an output is computed only when it, or something it depends on, is read (and
    /// a group that cannot be computed, a plant's acceleration for a huge torque, does
    /// not keep the others from being read). Before every step all stale groups are
    /// computed unless [`Model::STEP_USES_OUTPUTS`] is false.
    fn calculate_outputs(
        &mut self,
        group: usize,
        time: f64,
        values: &mut Values,
        log: &Logger,
    ) -> Result<(), ModelError>;

    /// Applies tunable parameters set after initialization (between steps): `values`
    /// hold the new values. Effective from the current communication point on: the
    /// outputs read after the set and the step that follows use them. An invalid
    /// combination is refused (checked as [`Model::initialize`] checks it); the layer
    /// then puts the old values back and answers fmi2Error, and the model must be left
    /// as it was. A model without tunable parameters is never called.
    fn tune(&mut self, time: f64, values: &Values, log: &Logger) -> Result<(), ModelError> {
        let _ = (time, values, log);
        Err(ModelError::error("this model has no tunable parameters"))
    }

    /// Advances the internal state from `time` to `time + step` with the inputs held.
    fn do_step(
        &mut self,
        time: f64,
        step: f64,
        values: &Values,
        log: &Logger,
    ) -> Result<(), ModelError>;

    /// Appends the internal state (not the variable values, which the layer saves)
    /// to `out` for FMU state serialization.
    fn save_state(&self, out: &mut Vec<u8>);

    /// Restores what [`Model::save_state`] wrote; `input` holds exactly those bytes.
    fn load_state(&mut self, input: &mut Reader<'_>) -> Result<(), String>;
}
