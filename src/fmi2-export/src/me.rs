//! FMI 2.0 Model Exchange (FMI 2.0, chapter 3) for a [`ContinuousModel`]: the
//! importer's solver integrates the continuous states, and asks for their derivatives,
//! which are the values of the model's own derivative variables (computed by its
//! `calculate_outputs`, the numbers a Co-Simulation step integrates). Time events come
//! from [`ContinuousModel::next_time_event`]; the model declares no event indicators.
//!
//! The entry points here check the calling sequence against the Model Exchange masks
//! ([`crate::instance::mask`]), their arguments (array sizes, null pointers, finite
//! values) and run behind the same panic firewall as the Co-Simulation ones
//! ([`crate::ffi::call`]). The functions common to both interfaces are those of
//! [`crate::ffi`], which follow the instance's interface.

use crate::ffi::call;
use crate::instance::{mask, Instance, Status};
use fmi2_sys::{Fmi2Boolean, Fmi2Component, Fmi2EventInfo, Fmi2Status, FMI2_FALSE, FMI2_TRUE};
use fmi_export::boundary::{slice, slice_mut, Guarded};
use fmi_export::session::{declared, Continuous};
use fmi_model::{Category, ContinuousModel};

impl<M: ContinuousModel> Instance<M> {
    fn continuous(&self) -> Continuous<'static> {
        let me = declared(&self.description.model_exchange);
        Continuous {
            states: me.states.len(),
            count: "nx",
            indicators: "ni",
            derivatives: &me.derivatives,
            derivative_needs: me.derivative_needs,
        }
    }

    /// fmi2NewDiscreteStates: no discrete state of the model changes at an event (the
    /// faults are functions of time); the next time event is announced.
    fn new_discrete_states(&mut self, info: &mut Fmi2EventInfo) -> Status {
        let next = self.session.next_time_event();
        *info = Fmi2EventInfo {
            new_discrete_states_needed: FMI2_FALSE,
            terminate_simulation: FMI2_FALSE,
            nominals_of_continuous_states_changed: FMI2_FALSE,
            values_of_continuous_states_changed: FMI2_FALSE,
            next_event_time_defined: if next.is_some() {
                FMI2_TRUE
            } else {
                FMI2_FALSE
            },
            next_event_time: next.unwrap_or(0.0),
        };
        if let Some(t) = next {
            if self.logger().is_enabled(Category::Events) {
                self.logger()
                    .event(&format!("fmi2NewDiscreteStates: next time event at {t} s"));
            }
        }
        Status::Ok
    }
}

/// A Model Exchange call: the firewall and sequence check of [`call`], then the check
/// that the instance runs Model Exchange, then `body`.
///
/// # Safety
/// As for [`call`].
unsafe fn me_call<M: ContinuousModel>(
    c: Fmi2Component,
    function: &str,
    allowed: u32,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Fmi2Status {
    call::<M>(c, function, allowed, |inst| {
        match inst.session.model_exchange_only(function) {
            Ok(()) => body(inst),
            Err(s) => s,
        }
    })
}

/// fmi2ExitInitializationMode of a model exported for both interfaces.
///
/// # Safety
/// FMI 2.0 pointer rules.
pub unsafe fn exit_initialization_mode<M: ContinuousModel>(c: Fmi2Component) -> Fmi2Status {
    const F: &str = "fmi2ExitInitializationMode";
    call::<M>(c, F, mask::EXIT_INITIALIZATION_MODE, |inst| {
        inst.session.exit_initialization_mode_either(F)
    })
}

/// # Safety
/// FMI 2.0 pointer rules.
pub unsafe fn enter_event_mode<M: ContinuousModel>(c: Fmi2Component) -> Fmi2Status {
    me_call::<M>(c, "fmi2EnterEventMode", mask::ENTER_EVENT_MODE, |inst| {
        inst.session.enter_event_mode()
    })
}

/// # Safety
/// FMI 2.0 pointer rules.
pub unsafe fn new_discrete_states<M: ContinuousModel>(
    c: Fmi2Component,
    event_info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    const F: &str = "fmi2NewDiscreteStates";
    me_call::<M>(c, F, mask::NEW_DISCRETE_STATES, |inst| {
        match slice_mut(event_info, 1) {
            Some([info]) => inst.new_discrete_states(info),
            _ => inst.fail(F, "fmi2eventInfo is null or misaligned"),
        }
    })
}

/// # Safety
/// FMI 2.0 pointer rules.
pub unsafe fn enter_continuous_time_mode<M: ContinuousModel>(c: Fmi2Component) -> Fmi2Status {
    me_call::<M>(
        c,
        "fmi2EnterContinuousTimeMode",
        mask::ENTER_CONTINUOUS_TIME_MODE,
        |inst| inst.session.enter_continuous_time_mode(),
    )
}

/// The model has no state events and no step-dependent discrete states: an event is
/// never requested (completedIntegratorStepNotNeeded is declared, but the call is
/// answered for importers that make it).
///
/// # Safety
/// FMI 2.0 pointer rules.
pub unsafe fn completed_integrator_step<M: ContinuousModel>(
    c: Fmi2Component,
    _no_set_fmu_state_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate_simulation: *mut Fmi2Boolean,
) -> Fmi2Status {
    const F: &str = "fmi2CompletedIntegratorStep";
    me_call::<M>(c, F, mask::COMPLETED_INTEGRATOR_STEP, |inst| {
        match (
            slice_mut(enter_event_mode, 1),
            slice_mut(terminate_simulation, 1),
        ) {
            (Some([enter]), Some([terminate])) => {
                *enter = FMI2_FALSE;
                *terminate = FMI2_FALSE;
                Status::Ok
            }
            _ => inst.fail(F, "enterEventMode or terminateSimulation is null"),
        }
    })
}

/// # Safety
/// FMI 2.0 pointer rules.
pub unsafe fn set_time<M: ContinuousModel>(c: Fmi2Component, time: f64) -> Fmi2Status {
    const F: &str = "fmi2SetTime";
    me_call::<M>(c, F, mask::SET_TIME, |inst| inst.session.set_time(F, time))
}

/// # Safety
/// FMI 2.0 pointer rules.
pub unsafe fn set_continuous_states<M: ContinuousModel>(
    c: Fmi2Component,
    x: *const f64,
    nx: usize,
) -> Fmi2Status {
    const F: &str = "fmi2SetContinuousStates";
    me_call::<M>(c, F, mask::SET_CONTINUOUS_STATES, |inst| {
        match slice(x, nx) {
            Some(x) => {
                let states = inst.continuous();
                inst.session.set_continuous_states(F, states, x)
            }
            None => inst.fail(F, "x is null but nx > 0"),
        }
    })
}

macro_rules! getter {
    ($name:ident, $fname:literal, $mask:expr, $method:ident, $array:literal, $count:literal) => {
        /// # Safety
        /// FMI 2.0 pointer rules.
        pub unsafe fn $name<M: ContinuousModel>(
            c: Fmi2Component,
            out: *mut f64,
            n: usize,
        ) -> Fmi2Status {
            me_call::<M>(c, $fname, $mask, |inst| match slice_mut(out, n) {
                Some(out) => {
                    let states = inst.continuous();
                    inst.session.$method($fname, states, out)
                }
                None => inst.fail($fname, concat!($array, " is null but ", $count, " > 0")),
            })
        }
    };
}

getter!(
    get_derivatives,
    "fmi2GetDerivatives",
    mask::GET_DERIVATIVES,
    get_derivatives,
    "derivatives",
    "nx"
);
getter!(
    get_event_indicators,
    "fmi2GetEventIndicators",
    mask::GET_EVENT_INDICATORS,
    get_event_indicators,
    "eventIndicators",
    "ni"
);
getter!(
    get_continuous_states,
    "fmi2GetContinuousStates",
    mask::GET_CONTINUOUS_STATES,
    get_continuous_states_initialized,
    "x",
    "nx"
);
getter!(
    get_nominals_of_continuous_states,
    "fmi2GetNominalsOfContinuousStates",
    mask::GET_NOMINALS,
    get_nominals,
    "x_nominal",
    "nx"
);
