//! FMI 3.0 Model Exchange (FMI 3.0, section 3) for a [`ContinuousModel`]: the importer's
//! solver integrates the continuous states; time events come from
//! [`ContinuousModel::next_time_event`]. The derivatives are the values of the
//! derivative variables, computed by the model's `calculate_outputs`.

use crate::description::Fmi3Description;
use crate::ffi::{call, Fmi3Instance, Fmi3Status, Fmi3String, Instantiation, LogCallback};
use crate::instance::{mask, Instance, Status};
use fmi_export::boundary::{slice, slice_mut, Guarded};
use fmi_export::session::{declared, Continuous};
use fmi_model::ContinuousModel;
use std::ffi::c_void;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// The size argument of the continuous-state arrays in FMI 3.0's messages.
const NX: &str = "nContinuousStates";

impl<M: ContinuousModel> Instance<M> {
    fn continuous(&self) -> Continuous<'static> {
        let me = declared(&self.description.model_exchange);
        Continuous {
            states: me.state_elements.len(),
            count: NX,
            indicators: "nEventIndicators",
            derivatives: &me.derivative_elements,
            derivative_needs: me.derivative_needs,
        }
    }
}

/// fmi3InstantiateModelExchange for model `M`.
///
/// # Safety
/// Pointers as the FMI 3.0 standard defines them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_model_exchange<M: ContinuousModel>(
    description: fn() -> &'static Fmi3Description,
    instance_name: Fmi3String,
    token: Fmi3String,
    resource_path: Fmi3String,
    _visible: bool,
    logging_on: bool,
    environment: *mut c_void,
    log_message: Option<LogCallback>,
) -> Fmi3Instance {
    let result = catch_unwind(AssertUnwindSafe(|| {
        let this = Instantiation::begin(
            "fmi3InstantiateModelExchange",
            description,
            instance_name,
            token,
            resource_path,
            logging_on,
            environment,
            log_message,
        )?;
        if this.description.model_exchange.is_none() {
            return this.refuse("this FMU does not declare Model Exchange");
        }
        Some(this.create::<M>(true))
    }));
    result.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// A Model Exchange call: the firewall and sequence check of [`call`], then the check
/// that the instance runs Model Exchange (a Co-Simulation one is refused by name),
/// then `body`.
///
/// # Safety
/// As for [`call`].
unsafe fn me_call<M: ContinuousModel>(
    c: Fmi3Instance,
    function: &str,
    allowed: u32,
    body: impl FnOnce(&mut Instance<M>) -> Status,
) -> Fmi3Status {
    call::<M>(c, function, allowed, |inst| {
        match inst.session.model_exchange_only(function) {
            Ok(()) => body(inst),
            Err(s) => s,
        }
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn exit_initialization_mode<M: ContinuousModel>(c: Fmi3Instance) -> Fmi3Status {
    const F: &str = "fmi3ExitInitializationMode";
    call::<M>(c, F, mask::EXIT_INITIALIZATION_MODE, |inst| {
        inst.session.exit_initialization_mode_either(F)
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn enter_event_mode<M: ContinuousModel>(c: Fmi3Instance) -> Fmi3Status {
    const F: &str = "fmi3EnterEventMode";
    me_call::<M>(c, F, mask::ENTER_EVENT_MODE, |inst| {
        inst.session.enter_event_mode()
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn enter_continuous_time_mode<M: ContinuousModel>(c: Fmi3Instance) -> Fmi3Status {
    const F: &str = "fmi3EnterContinuousTimeMode";
    me_call::<M>(c, F, mask::ENTER_CONTINUOUS_TIME_MODE, |inst| {
        inst.session.enter_continuous_time_mode()
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
#[allow(clippy::too_many_arguments)]
pub unsafe fn update_discrete_states<M: ContinuousModel>(
    c: Fmi3Instance,
    discrete_states_need_update: *mut bool,
    terminate_simulation: *mut bool,
    nominals_changed: *mut bool,
    values_changed: *mut bool,
    next_event_time_defined: *mut bool,
    next_event_time: *mut f64,
) -> Fmi3Status {
    const F: &str = "fmi3UpdateDiscreteStates";
    me_call::<M>(c, F, mask::UPDATE_DISCRETE_STATES, |inst| {
        if discrete_states_need_update.is_null()
            || terminate_simulation.is_null()
            || nominals_changed.is_null()
            || values_changed.is_null()
            || next_event_time_defined.is_null()
            || next_event_time.is_null()
        {
            return inst.fail(F, "an output argument is null");
        }
        let next = inst.session.next_time_event();
        *discrete_states_need_update = false;
        *terminate_simulation = false;
        *nominals_changed = false;
        *values_changed = false;
        *next_event_time_defined = next.is_some();
        *next_event_time = next.unwrap_or(0.0);
        Status::Ok
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn completed_integrator_step<M: ContinuousModel>(
    c: Fmi3Instance,
    enter_event_mode: *mut bool,
    terminate_simulation: *mut bool,
) -> Fmi3Status {
    const F: &str = "fmi3CompletedIntegratorStep";
    me_call::<M>(c, F, mask::COMPLETED_INTEGRATOR_STEP, |inst| {
        if enter_event_mode.is_null() || terminate_simulation.is_null() {
            return inst.fail(F, "enterEventMode or terminateSimulation is null");
        }
        *enter_event_mode = false;
        *terminate_simulation = false;
        Status::Ok
    })
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn set_time<M: ContinuousModel>(c: Fmi3Instance, time: f64) -> Fmi3Status {
    const F: &str = "fmi3SetTime";
    me_call::<M>(c, F, mask::SET_TIME, |inst| inst.session.set_time(F, time))
}

/// # Safety
/// FMI 3.0 pointer rules.
pub unsafe fn set_continuous_states<M: ContinuousModel>(
    c: Fmi3Instance,
    x: *const f64,
    n: usize,
) -> Fmi3Status {
    const F: &str = "fmi3SetContinuousStates";
    me_call::<M>(c, F, mask::SET_CONTINUOUS_STATES, |inst| {
        match slice(x, n) {
            Some(x) => {
                let states = inst.continuous();
                inst.session.set_continuous_states(F, states, x)
            }
            None => inst.fail(F, "continuousStates is null but nContinuousStates > 0"),
        }
    })
}

macro_rules! getter {
    ($name:ident, $fname:literal, $method:ident) => {
        /// # Safety
        /// FMI 3.0 pointer rules.
        pub unsafe fn $name<M: ContinuousModel>(
            c: Fmi3Instance,
            out: *mut f64,
            n: usize,
        ) -> Fmi3Status {
            me_call::<M>(c, $fname, mask::GET_CONTINUOUS, |inst| {
                match slice_mut(out, n) {
                    Some(out) => {
                        let states = inst.continuous();
                        inst.session.$method($fname, states, out)
                    }
                    None => inst.fail($fname, "the array is null but its size > 0"),
                }
            })
        }
    };
}

getter!(
    get_continuous_states,
    "fmi3GetContinuousStates",
    get_continuous_states
);
getter!(
    get_continuous_state_derivatives,
    "fmi3GetContinuousStateDerivatives",
    get_derivatives
);
getter!(
    get_nominals_of_continuous_states,
    "fmi3GetNominalsOfContinuousStates",
    get_nominals
);
getter!(
    get_event_indicators,
    "fmi3GetEventIndicators",
    get_event_indicators
);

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
        #[no_mangle]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            name: Fmi3String,
            token: Fmi3String,
            resources: Fmi3String,
            visible: bool,
            logging_on: bool,
            env: *mut c_void,
            log: Log,
        ) -> Fmi3Instance {
            me::instantiate_model_exchange::<M>(
                description,
                name,
                token,
                resources,
                visible,
                logging_on,
                env,
                log,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(c: Fmi3Instance) -> Fmi3Status {
            me::exit_initialization_mode::<M>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterEventMode(c: Fmi3Instance) -> Fmi3Status {
            me::enter_event_mode::<M>(c)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
            c: Fmi3Instance,
            need_update: *mut bool,
            terminate: *mut bool,
            nominals_changed: *mut bool,
            values_changed: *mut bool,
            next_defined: *mut bool,
            next: *mut f64,
        ) -> Fmi3Status {
            me::update_discrete_states::<M>(
                c,
                need_update,
                terminate,
                nominals_changed,
                values_changed,
                next_defined,
                next,
            )
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: Fmi3Instance) -> Fmi3Status {
            me::enter_continuous_time_mode::<M>(c)
        }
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
        pub unsafe extern "C" fn fmi3SetTime(c: Fmi3Instance, t: f64) -> Fmi3Status {
            me::set_time::<M>(c, t)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3SetContinuousStates(
            c: Fmi3Instance,
            x: *const f64,
            n: usize,
        ) -> Fmi3Status {
            me::set_continuous_states::<M>(c, x, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
            c: Fmi3Instance,
            dx: *mut f64,
            n: usize,
        ) -> Fmi3Status {
            me::get_continuous_state_derivatives::<M>(c, dx, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetEventIndicators(
            c: Fmi3Instance,
            z: *mut f64,
            n: usize,
        ) -> Fmi3Status {
            me::get_event_indicators::<M>(c, z, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetContinuousStates(
            c: Fmi3Instance,
            x: *mut f64,
            n: usize,
        ) -> Fmi3Status {
            me::get_continuous_states::<M>(c, x, n)
        }
        #[no_mangle]
        pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
            c: Fmi3Instance,
            x: *mut f64,
            n: usize,
        ) -> Fmi3Status {
            me::get_nominals_of_continuous_states::<M>(c, x, n)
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
