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
use fmi_export::boundary::{slice_mut, Guarded};
use fmi_export::session::{declared, Continuous, StateArray};
use fmi_model::{Category, ContinuousModel};

impl<M: ContinuousModel> Instance<M> {
    fn continuous(&self) -> Continuous<'static> {
        let me = declared(&self.description.model_exchange);
        Continuous {
            states: me.states.len(),
            count: "nx",
            indicators: "ni",
            array: "x",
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

// me_call and the Model Exchange calls both versions make alike.
fmi_export::model_exchange_entry_points!("fmi2", Fmi2Component, Fmi2Status);

// The Model Exchange calls (`|inst, f|`: `f` the C name).
fmi_export::firewalled_entry_points! {
    me_call, Fmi2Component, Fmi2Status, ContinuousModel;
    new_discrete_states(event_info: *mut Fmi2EventInfo)
        = "fmi2NewDiscreteStates", mask::NEW_DISCRETE_STATES
        => |inst, f| match slice_mut(event_info, 1) {
            Some([info]) => inst.new_discrete_states(info),
            _ => inst.fail(f, "fmi2eventInfo is null or misaligned"),
        };
    /// The model has no state events and no step-dependent discrete states: an event
    /// is never requested (completedIntegratorStepNotNeeded is declared, but the call
    /// is answered for importers that make it).
    completed_integrator_step(
        _no_set_fmu_state_prior: Fmi2Boolean,
        enter_event_mode: *mut Fmi2Boolean,
        terminate_simulation: *mut Fmi2Boolean
    ) = "fmi2CompletedIntegratorStep", mask::COMPLETED_INTEGRATOR_STEP
        => |inst, f| match (slice_mut(enter_event_mode, 1), slice_mut(terminate_simulation, 1)) {
            (Some([enter]), Some([terminate])) => {
                *enter = FMI2_FALSE;
                *terminate = FMI2_FALSE;
                Status::Ok
            }
            _ => inst.fail(f, "enterEventMode or terminateSimulation is null"),
        };
}

/// The reads of an array per continuous state: `out` of `n` elements (the C names of
/// the array and of its size for the messages), the array named by the `StateArray`
/// given.
macro_rules! state_arrays {
    ($($name:ident = $function:literal, $mask:ident, $which:ident, $array:literal, $count:literal;)*) => {
        fmi_export::firewalled_entry_points! {
            me_call, Fmi2Component, Fmi2Status, ContinuousModel;
            $(
                $name(out: *mut f64, n: usize) = $function, mask::$mask => |inst, f| {
                    let (states, null) = (inst.continuous(), concat!($array, " is null but ", $count, " > 0"));
                    inst.session.get_state_array(f, states, StateArray::$which, slice_mut(out, n), null)
                };
            )*
        }
    };
}

state_arrays! {
    get_derivatives = "fmi2GetDerivatives", GET_DERIVATIVES, Derivatives, "derivatives", "nx";
    get_event_indicators = "fmi2GetEventIndicators", GET_EVENT_INDICATORS, EventIndicators,
        "eventIndicators", "ni";
    get_continuous_states = "fmi2GetContinuousStates", GET_CONTINUOUS_STATES, StatesInitialized,
        "x", "nx";
    get_nominals_of_continuous_states = "fmi2GetNominalsOfContinuousStates", GET_NOMINALS,
        Nominals, "x_nominal", "nx";
}
