//! The FMI 2.0 functions of a model linked into this process, as a [`Functions`]
//! table: the same generic entry points of `fmi2_export::ffi` that
//! `export_fmi2!` stamps out in the FMUs' shared libraries, without the dlopen.
//!
//! The fuzz targets use it, so that the code they exercise is built with their
//! coverage instrumentation; everything else goes through the packaged FMUs.

use crate::adversary::Target;
use fmi2_export::ffi::{self as f, Fmi2CallbackFunctions, Fmi2Status};
use fmi2_export::{Description, Model};
use fmi2_host::Functions;
use fmu_models::{AftcFmu, Puma560Fmu};
use std::ffi::{c_char, c_int, c_void};
use std::sync::OnceLock;

type Component = *mut c_void;
type Vr = u32;

/// A model with its description built once per process, as in its cdylib.
pub trait Exported: Model {
    fn description() -> &'static Description;
}

impl Exported for Puma560Fmu {
    fn description() -> &'static Description {
        static D: OnceLock<Description> = OnceLock::new();
        D.get_or_init(|| Description::new(Self::definition()).expect("valid definition"))
    }
}

impl Exported for AftcFmu {
    fn description() -> &'static Description {
        static D: OnceLock<Description> = OnceLock::new();
        D.get_or_init(|| Description::new(Self::definition()).expect("valid definition"))
    }
}

unsafe extern "C" fn types_platform() -> *const c_char {
    f::TYPES_PLATFORM.as_ptr()
}
unsafe extern "C" fn version() -> *const c_char {
    f::VERSION.as_ptr()
}
unsafe extern "C" fn set_debug_logging<M: Exported>(
    c: Component,
    on: c_int,
    n: usize,
    cats: *const *const c_char,
) -> Fmi2Status {
    f::set_debug_logging::<M>(c, on, n, cats)
}
unsafe extern "C" fn instantiate<M: Exported>(
    name: *const c_char,
    kind: c_int,
    guid: *const c_char,
    resources: *const c_char,
    functions: *const Fmi2CallbackFunctions,
    visible: c_int,
    logging_on: c_int,
) -> Component {
    f::instantiate::<M>(
        M::description,
        name,
        kind,
        guid,
        resources,
        functions,
        visible,
        logging_on,
    )
}
unsafe extern "C" fn free_instance<M: Exported>(c: Component) {
    f::free_instance::<M>(c)
}
unsafe extern "C" fn setup_experiment<M: Exported>(
    c: Component,
    tol_defined: c_int,
    tol: f64,
    start: f64,
    stop_defined: c_int,
    stop: f64,
) -> Fmi2Status {
    f::setup_experiment::<M>(c, tol_defined, tol, start, stop_defined, stop)
}
unsafe extern "C" fn enter_initialization_mode<M: Exported>(c: Component) -> Fmi2Status {
    f::enter_initialization_mode::<M>(c)
}
unsafe extern "C" fn exit_initialization_mode<M: Exported>(c: Component) -> Fmi2Status {
    f::exit_initialization_mode::<M>(c)
}
unsafe extern "C" fn terminate<M: Exported>(c: Component) -> Fmi2Status {
    f::terminate::<M>(c)
}
unsafe extern "C" fn reset<M: Exported>(c: Component) -> Fmi2Status {
    f::reset::<M>(c)
}
unsafe extern "C" fn get_real<M: Exported>(
    c: Component,
    vr: *const Vr,
    n: usize,
    v: *mut f64,
) -> Fmi2Status {
    f::get_real::<M>(c, vr, n, v)
}
unsafe extern "C" fn get_integer<M: Exported>(
    c: Component,
    vr: *const Vr,
    n: usize,
    v: *mut c_int,
) -> Fmi2Status {
    f::get_integer::<M>(c, vr, n, v)
}
unsafe extern "C" fn get_boolean<M: Exported>(
    c: Component,
    vr: *const Vr,
    n: usize,
    v: *mut c_int,
) -> Fmi2Status {
    f::get_boolean::<M>(c, vr, n, v)
}
unsafe extern "C" fn get_string<M: Exported>(
    c: Component,
    vr: *const Vr,
    n: usize,
    v: *mut *const c_char,
) -> Fmi2Status {
    f::get_string::<M>(c, vr, n, v)
}
unsafe extern "C" fn set_real<M: Exported>(
    c: Component,
    vr: *const Vr,
    n: usize,
    v: *const f64,
) -> Fmi2Status {
    f::set_real::<M>(c, vr, n, v)
}
unsafe extern "C" fn set_integer<M: Exported>(
    c: Component,
    vr: *const Vr,
    n: usize,
    v: *const c_int,
) -> Fmi2Status {
    f::set_integer::<M>(c, vr, n, v)
}
unsafe extern "C" fn set_boolean<M: Exported>(
    c: Component,
    vr: *const Vr,
    n: usize,
    v: *const c_int,
) -> Fmi2Status {
    f::set_boolean::<M>(c, vr, n, v)
}
unsafe extern "C" fn set_string<M: Exported>(
    c: Component,
    vr: *const Vr,
    n: usize,
    v: *const *const c_char,
) -> Fmi2Status {
    f::set_string::<M>(c, vr, n, v)
}
unsafe extern "C" fn get_fmu_state<M: Exported>(c: Component, s: *mut *mut c_void) -> Fmi2Status {
    f::get_fmu_state::<M>(c, s)
}
unsafe extern "C" fn set_fmu_state<M: Exported>(c: Component, s: *mut c_void) -> Fmi2Status {
    f::set_fmu_state::<M>(c, s)
}
unsafe extern "C" fn free_fmu_state<M: Exported>(c: Component, s: *mut *mut c_void) -> Fmi2Status {
    f::free_fmu_state::<M>(c, s)
}
unsafe extern "C" fn serialized_size<M: Exported>(
    c: Component,
    s: *mut c_void,
    size: *mut usize,
) -> Fmi2Status {
    f::serialized_fmu_state_size::<M>(c, s, size)
}
unsafe extern "C" fn serialize<M: Exported>(
    c: Component,
    s: *mut c_void,
    bytes: *mut c_char,
    size: usize,
) -> Fmi2Status {
    f::serialize_fmu_state::<M>(c, s, bytes, size)
}
unsafe extern "C" fn deserialize<M: Exported>(
    c: Component,
    bytes: *const c_char,
    size: usize,
    s: *mut *mut c_void,
) -> Fmi2Status {
    f::deserialize_fmu_state::<M>(c, bytes, size, s)
}
unsafe extern "C" fn directional_derivative<M: Exported>(
    c: Component,
    _u: *const Vr,
    _nu: usize,
    _k: *const Vr,
    _nk: usize,
    _dk: *const f64,
    _du: *mut f64,
) -> Fmi2Status {
    f::get_directional_derivative::<M>(c)
}
unsafe extern "C" fn set_input_derivatives<M: Exported>(
    c: Component,
    _vr: *const Vr,
    _n: usize,
    _order: *const c_int,
    _v: *const f64,
) -> Fmi2Status {
    f::set_real_input_derivatives::<M>(c)
}
unsafe extern "C" fn get_output_derivatives<M: Exported>(
    c: Component,
    _vr: *const Vr,
    _n: usize,
    _order: *const c_int,
    _v: *mut f64,
) -> Fmi2Status {
    f::get_real_output_derivatives::<M>(c)
}
unsafe extern "C" fn do_step<M: Exported>(c: Component, t: f64, h: f64, p: c_int) -> Fmi2Status {
    f::do_step::<M>(c, t, h, p)
}
unsafe extern "C" fn cancel_step<M: Exported>(c: Component) -> Fmi2Status {
    f::cancel_step::<M>(c)
}
unsafe extern "C" fn get_status<M: Exported>(
    c: Component,
    kind: c_int,
    v: *mut Fmi2Status,
) -> Fmi2Status {
    f::get_status::<M>(c, kind, v)
}
unsafe extern "C" fn get_real_status<M: Exported>(
    c: Component,
    kind: c_int,
    v: *mut f64,
) -> Fmi2Status {
    f::get_real_status::<M>(c, kind, v)
}
unsafe extern "C" fn get_integer_status<M: Exported>(
    c: Component,
    kind: c_int,
    v: *mut c_int,
) -> Fmi2Status {
    f::get_integer_status::<M>(c, kind, v)
}
unsafe extern "C" fn get_boolean_status<M: Exported>(
    c: Component,
    kind: c_int,
    v: *mut c_int,
) -> Fmi2Status {
    f::get_boolean_status::<M>(c, kind, v)
}
unsafe extern "C" fn get_string_status<M: Exported>(
    c: Component,
    kind: c_int,
    v: *mut *const c_char,
) -> Fmi2Status {
    f::get_string_status::<M>(c, kind, v)
}

/// The 34 functions of model `M`, called in this process.
pub fn functions<M: Exported>() -> Functions {
    Functions {
        fmi2GetTypesPlatform: types_platform,
        fmi2GetVersion: version,
        fmi2SetDebugLogging: set_debug_logging::<M>,
        fmi2Instantiate: instantiate::<M>,
        fmi2FreeInstance: free_instance::<M>,
        fmi2SetupExperiment: setup_experiment::<M>,
        fmi2EnterInitializationMode: enter_initialization_mode::<M>,
        fmi2ExitInitializationMode: exit_initialization_mode::<M>,
        fmi2Terminate: terminate::<M>,
        fmi2Reset: reset::<M>,
        fmi2GetReal: get_real::<M>,
        fmi2GetInteger: get_integer::<M>,
        fmi2GetBoolean: get_boolean::<M>,
        fmi2GetString: get_string::<M>,
        fmi2SetReal: set_real::<M>,
        fmi2SetInteger: set_integer::<M>,
        fmi2SetBoolean: set_boolean::<M>,
        fmi2SetString: set_string::<M>,
        fmi2GetFMUstate: get_fmu_state::<M>,
        fmi2SetFMUstate: set_fmu_state::<M>,
        fmi2FreeFMUstate: free_fmu_state::<M>,
        fmi2SerializedFMUstateSize: serialized_size::<M>,
        fmi2SerializeFMUstate: serialize::<M>,
        fmi2DeSerializeFMUstate: deserialize::<M>,
        fmi2GetDirectionalDerivative: directional_derivative::<M>,
        fmi2SetRealInputDerivatives: set_input_derivatives::<M>,
        fmi2GetRealOutputDerivatives: get_output_derivatives::<M>,
        fmi2DoStep: do_step::<M>,
        fmi2CancelStep: cancel_step::<M>,
        fmi2GetStatus: get_status::<M>,
        fmi2GetRealStatus: get_real_status::<M>,
        fmi2GetIntegerStatus: get_integer_status::<M>,
        fmi2GetBooleanStatus: get_boolean_status::<M>,
        fmi2GetStringStatus: get_string_status::<M>,
    }
}

/// Both models, called in-process (so that the fuzzers' instrumentation sees the
/// layer), as [`Target`]s of the adversarial driver; built once per process.
pub fn targets() -> &'static [Target<'static>; 2] {
    static TARGETS: OnceLock<[Target<'static>; 2]> = OnceLock::new();
    TARGETS.get_or_init(|| {
        let puma = Box::leak(Box::new(functions::<Puma560Fmu>()));
        let aftc = Box::leak(Box::new(functions::<AftcFmu>()));
        // The resource location is only checked for its form.
        let uri = || "file:///fuzz/resources".to_string();
        [
            Target::new(puma, &fmu_build::PUMA560, uri()),
            Target::new(aftc, &fmu_build::AFTC, uri()),
        ]
    })
}
