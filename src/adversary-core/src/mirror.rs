//! What a driver knows of one instance (or of the instance an FMU state was taken
//! from), in either version: its state in the version's state machine (the export
//! layer's enum of the standard's states, [`StateMachine`]; which function each
//! state allows is the oracle's own, in each version's `Group`), its experiment's
//! times, whether a step was discarded and whether the model's numbers may give out.

pub use fmi2_export::fmi_export::session::StateMachine;

/// The model of one instance.
#[derive(Clone, Debug, PartialEq)]
pub struct Mirror<S> {
    pub state: S,
    /// Instantiated for Model Exchange (FMI 3.0; the FMI 2.0 driver frees its Model
    /// Exchange instances at once, so its mirrors are all Co-Simulation ones).
    pub me: bool,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// A step was discarded (FMI 2.0's fmi2Terminated, FMI 3.0's
    /// terminateSimulation): no further step.
    pub halted: bool,
    /// A parameter was changed, an input or a continuous state given a large value:
    /// the model's numbers may then refuse (Error) or diverge (Discard), so the calls
    /// that compute are allowed those outcomes. Otherwise they must succeed.
    pub hostile: bool,
}

impl<S: StateMachine> Mirror<S> {
    /// A new instance (`me`: of Model Exchange).
    pub fn new(me: bool) -> Self {
        Mirror {
            state: S::INSTANTIATED,
            me,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            halted: false,
            hostile: false,
        }
    }

    /// fmi*Reset: a new instance of the same interface.
    pub fn reset(&mut self) {
        *self = Mirror::new(self.me);
    }

    /// Times far from any experiment of the models (a wild start time): the model's
    /// numbers may give out there.
    pub fn extreme(&self) -> bool {
        self.time.abs() > 1e6 || self.start_time.abs() > 1e6
    }

    /// Time, start time and stop time, for [`crate::StepRules`].
    pub fn times(&self) -> (f64, f64, Option<f64>) {
        (self.time, self.start_time, self.stop_time)
    }

    /// The functions allowed in every state but the fatal one (the FMU-state
    /// functions, SetDebugLogging, Reset) are allowed.
    pub fn alive(&self) -> bool {
        self.state != S::FATAL
    }

    /// A state taken from `state` may be restored into this instance: a state holds
    /// the modes of its interface (Model Exchange states go to Model Exchange
    /// instances only, Co-Simulation ones to Co-Simulation instances).
    pub fn fits(&self, state: &Mirror<S>) -> bool {
        self.me == state.me
    }

    /// Restoring this state from bytes may be refused by the model (hostile
    /// parameters past initialization are checked again).
    pub fn restore_may_refuse(&self) -> bool {
        self.hostile && self.state != S::INSTANTIATED && self.state != S::INITIALIZATION_MODE
    }
}
