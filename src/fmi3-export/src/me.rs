//! FMI 3.0 Model Exchange (FMI 3.0, section 3) for a [`ContinuousModel`]: the importer's
//! solver integrates the continuous states; time events come from
//! [`ContinuousModel::next_time_event`]. The derivatives are the values of the
//! derivative variables, computed by the model's `calculate_outputs`.

use crate::description::Fmi3Description;
use crate::ffi::{call, Fmi3Instance, Fmi3Status, InstantiateArgs, Instantiation};
use crate::instance::{mask, Instance, Status};
use fmi_export::boundary::{slice_mut, Guarded};
use fmi_export::session::{declared, Continuous, StateArray};
use fmi_model::ContinuousModel;

/// The size argument of the continuous-state arrays in FMI 3.0's messages.
const NX: &str = "nContinuousStates";

impl<M: ContinuousModel> Instance<M> {
    fn continuous(&self) -> Continuous<'static> {
        let me = declared(&self.description.model_exchange);
        Continuous {
            states: me.state_elements.len(),
            count: NX,
            indicators: "nEventIndicators",
            array: "continuousStates",
            derivatives: &me.derivative_elements,
            derivative_needs: me.derivative_needs,
        }
    }
}

/// fmi3InstantiateModelExchange for model `M`.
///
/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
pub unsafe fn instantiate_model_exchange<M: ContinuousModel>(
    description: fn() -> &'static Fmi3Description,
    args: InstantiateArgs,
) -> Fmi3Instance {
    Instantiation::guarded(description, args, |this| {
        if this.description.model_exchange.is_none() {
            return this.refuse("this FMU does not declare Model Exchange");
        }
        Some(this.create::<M>(true))
    })
}

// me_call and the Model Exchange calls both versions make alike.
fmi_export::model_exchange_entry_points!("fmi3", Fmi3Instance, Fmi3Status);

// The Model Exchange calls (`|inst, f|`: `f` the C name).
fmi_export::firewalled_entry_points! {
    me_call, Fmi3Instance, Fmi3Status, ContinuousModel;
    update_discrete_states(
        discrete_states_need_update: *mut bool,
        terminate_simulation: *mut bool,
        nominals_changed: *mut bool,
        values_changed: *mut bool,
        next_event_time_defined: *mut bool,
        next_event_time: *mut f64
    ) = "fmi3UpdateDiscreteStates", mask::UPDATE_DISCRETE_STATES => |inst, f| {
        if discrete_states_need_update.is_null()
            || terminate_simulation.is_null()
            || nominals_changed.is_null()
            || values_changed.is_null()
            || next_event_time_defined.is_null()
            || next_event_time.is_null()
        {
            return inst.fail(f, "an output argument is null");
        }
        let next = inst.session.next_time_event();
        *discrete_states_need_update = false;
        *terminate_simulation = false;
        *nominals_changed = false;
        *values_changed = false;
        *next_event_time_defined = next.is_some();
        *next_event_time = next.unwrap_or(0.0);
        Status::Ok
    };
    completed_integrator_step(enter_event_mode: *mut bool, terminate_simulation: *mut bool)
        = "fmi3CompletedIntegratorStep", mask::COMPLETED_INTEGRATOR_STEP => |inst, f| {
        if enter_event_mode.is_null() || terminate_simulation.is_null() {
            return inst.fail(f, "enterEventMode or terminateSimulation is null");
        }
        *enter_event_mode = false;
        *terminate_simulation = false;
        Status::Ok
    };
}

/// The reads of an array per continuous state: `out` of `n` elements, the array
/// named by the `StateArray` given.
macro_rules! state_arrays {
    ($($name:ident = $function:literal, $which:ident;)*) => {
        fmi_export::firewalled_entry_points! {
            me_call, Fmi3Instance, Fmi3Status, ContinuousModel;
            $(
                $name(out: *mut f64, n: usize) = $function, mask::GET_CONTINUOUS => |inst, f| {
                    let (states, null) = (inst.continuous(), "the array is null but its size > 0");
                    inst.session.get_state_array(f, states, StateArray::$which, slice_mut(out, n), null)
                };
            )*
        }
    };
}

state_arrays! {
    get_continuous_states = "fmi3GetContinuousStates", States;
    get_continuous_state_derivatives = "fmi3GetContinuousStateDerivatives", Derivatives;
    get_nominals_of_continuous_states = "fmi3GetNominalsOfContinuousStates", Nominals;
    get_event_indicators = "fmi3GetEventIndicators", EventIndicators;
}

/// fmi3GetNumberOfContinuousStates (`event_indicators` false) and
/// fmi3GetNumberOfEventIndicators (true; the model declares none).
///
/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn get_number_of<M: ContinuousModel>(
    c: Fmi3Instance,
    event_indicators: bool,
    n: *mut usize,
) -> Fmi3Status {
    let (function, argument) = if event_indicators {
        ("fmi3GetNumberOfEventIndicators", "nEventIndicators")
    } else {
        ("fmi3GetNumberOfContinuousStates", NX)
    };
    me_call::<M>(c, function, mask::NUMBER_OF, |inst| {
        if n.is_null() {
            return inst.fail(function, &format!("{argument} is null"));
        }
        *n = if event_indicators {
            0
        } else {
            inst.continuous().states
        };
        Status::Ok
    })
}

/// The description and the Model Exchange entry points of a [`fmi_model::ContinuousModel`].
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_model_exchange {
    () => {
        use $crate::me;

        /// The description with Model Exchange.
        fn build_description() -> $crate::Fmi3Description {
            $crate::Fmi3Description::with_model_exchange(
                <M as $crate::fmi_model::Model>::definition(),
                <M as $crate::fmi_model::ContinuousModel>::continuous_states(),
            )
            .expect("the model definition is checked by the model's tests")
        }
        $crate::fmi_export::description_cache!($crate::Fmi3Description, build_description);
        $crate::__fmi3_instantiate!(
            fmi3InstantiateModelExchange(;) => |args| me::instantiate_model_exchange::<M>(description, args);
        );
        $crate::__fmi3_forward!(
            fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3Status
                => me::exit_initialization_mode;
            fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status => me::enter_event_mode;
            fmi3UpdateDiscreteStates(
                c: Fmi3Instance,
                need_update: *mut bool,
                terminate: *mut bool,
                nominals_changed: *mut bool,
                values_changed: *mut bool,
                next_defined: *mut bool,
                next: *mut f64
            ) -> Fmi3Status => me::update_discrete_states;
            fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status
                => me::enter_continuous_time_mode;
            fmi3SetTime(c: Fmi3Instance, t: f64) -> Fmi3Status => me::set_time;
            fmi3SetContinuousStates(c: Fmi3Instance, x: *const f64, n: usize) -> Fmi3Status
                => me::set_continuous_states;
            fmi3GetContinuousStateDerivatives(c: Fmi3Instance, dx: *mut f64, n: usize)
                -> Fmi3Status => me::get_continuous_state_derivatives;
            fmi3GetEventIndicators(c: Fmi3Instance, z: *mut f64, n: usize) -> Fmi3Status
                => me::get_event_indicators;
            fmi3GetContinuousStates(c: Fmi3Instance, x: *mut f64, n: usize) -> Fmi3Status
                => me::get_continuous_states;
            fmi3GetNominalsOfContinuousStates(c: Fmi3Instance, x: *mut f64, n: usize)
                -> Fmi3Status => me::get_nominals_of_continuous_states;
        );
        #[no_mangle]
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
            c: Fmi3Instance,
            _no_prior: bool,
            enter_event_mode: *mut bool,
            terminate: *mut bool,
        ) -> Fmi3Status {
            me::completed_integrator_step::<M>(c, enter_event_mode, terminate)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
            c: Fmi3Instance,
            n: *mut usize,
        ) -> Fmi3Status {
            me::get_number_of::<M>(c, true, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
            c: Fmi3Instance,
            n: *mut usize,
        ) -> Fmi3Status {
            me::get_number_of::<M>(c, false, n)
        }
    };
}
