//! A small FMI 3.0 Co-Simulation master: unzips a `.fmu`, reads the variables of its
//! modelDescription.xml, dlopens its binary and calls it through the C ABI. The FMI
//! 3.0 tests and benchmarks use it; all host-side unsafe code of FMI 3.0 is here,
//! with the part that does not depend on the FMI version (unzip, dlopen, dlsym, the
//! log sink) in `fmu-loader`, shared with the FMI 2.0 host.

// Every unsafe operation of the importer is here, each in a block that says why it
// is sound.
#![deny(unsafe_op_in_unsafe_fn, clippy::undocumented_unsafe_blocks)]

use fmu_loader::{Library, LibraryError};

mod error;
mod raw;
pub use error::host_errors;
pub use error::{
    CallError3, DescriptionError3, Error3, Fmi3, InstantiateError3, LoadError3, VariableError3,
};
pub use raw::{RawFunction, RawFunctions, RAW_FUNCTION_NAMES};

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::path::{Path, PathBuf};

/// Collects what an instance logs (the FMI 2.0 host's sink).
pub use fmu_loader::LogSink as LogSink3;

mod description;
pub use description::{ModelInfo3, Variable3};

/// The binaries folder of this platform in an FMI 3.0 archive.
pub const PLATFORM: &str = "x86_64-linux";

type Inst = *mut c_void;
type Vr = u32;
type Status = c_int;
type LogCallback = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);
/// fmi3Get{Type} and fmi3Set{Type} of a type whose values are `T`.
type GetFn<T> = unsafe extern "C" fn(Inst, *const Vr, usize, *mut T, usize) -> Status;
type SetFn<T> = unsafe extern "C" fn(Inst, *const Vr, usize, *const T, usize) -> Status;

/// fmi3Status values.
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;

/// The C functions of an FMI 3.0 Co-Simulation binary that this master calls.
#[allow(non_snake_case)]
pub struct Functions {
    pub fmi3GetVersion: unsafe extern "C" fn() -> *const c_char,
    pub fmi3SetDebugLogging:
        unsafe extern "C" fn(Inst, bool, usize, *const *const c_char) -> Status,
    pub fmi3InstantiateCoSimulation: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        bool,
        bool,
        bool,
        bool,
        *const Vr,
        usize,
        *mut c_void,
        Option<LogCallback>,
        *const c_void,
    ) -> Inst,
    pub fmi3InstantiateModelExchange: unsafe extern "C" fn(
        *const c_char,
        *const c_char,
        *const c_char,
        bool,
        bool,
        *mut c_void,
        Option<LogCallback>,
    ) -> Inst,
    pub fmi3FreeInstance: unsafe extern "C" fn(Inst),
    pub fmi3EnterInitializationMode:
        unsafe extern "C" fn(Inst, bool, f64, f64, bool, f64) -> Status,
    pub fmi3ExitInitializationMode: unsafe extern "C" fn(Inst) -> Status,
    pub fmi3EnterEventMode: unsafe extern "C" fn(Inst) -> Status,
    pub fmi3Terminate: unsafe extern "C" fn(Inst) -> Status,
    pub fmi3Reset: unsafe extern "C" fn(Inst) -> Status,
    pub fmi3GetFloat64: unsafe extern "C" fn(Inst, *const Vr, usize, *mut f64, usize) -> Status,
    pub fmi3SetFloat64: unsafe extern "C" fn(Inst, *const Vr, usize, *const f64, usize) -> Status,
    pub fmi3GetInt32: unsafe extern "C" fn(Inst, *const Vr, usize, *mut i32, usize) -> Status,
    pub fmi3GetInt64: unsafe extern "C" fn(Inst, *const Vr, usize, *mut i64, usize) -> Status,
    pub fmi3SetInt64: unsafe extern "C" fn(Inst, *const Vr, usize, *const i64, usize) -> Status,
    pub fmi3GetBoolean: unsafe extern "C" fn(Inst, *const Vr, usize, *mut u8, usize) -> Status,
    pub fmi3SetBoolean: unsafe extern "C" fn(Inst, *const Vr, usize, *const u8, usize) -> Status,
    pub fmi3GetFloat32: unsafe extern "C" fn(Inst, *const Vr, usize, *mut f32, usize) -> Status,
    pub fmi3GetFMUState: unsafe extern "C" fn(Inst, *mut *mut c_void) -> Status,
    pub fmi3SetFMUState: unsafe extern "C" fn(Inst, *mut c_void) -> Status,
    pub fmi3FreeFMUState: unsafe extern "C" fn(Inst, *mut *mut c_void) -> Status,
    pub fmi3SerializedFMUStateSize: unsafe extern "C" fn(Inst, *mut c_void, *mut usize) -> Status,
    pub fmi3SerializeFMUState: unsafe extern "C" fn(Inst, *mut c_void, *mut u8, usize) -> Status,
    pub fmi3DeserializeFMUState:
        unsafe extern "C" fn(Inst, *const u8, usize, *mut *mut c_void) -> Status,
    pub fmi3DoStep: unsafe extern "C" fn(
        Inst,
        f64,
        f64,
        bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> Status,
}

/// A loaded FMI 3.0 FMU: the extracted archive, its description and its binary.
pub struct Fmu3 {
    pub info: ModelInfo3,
    pub dir: PathBuf,
    /// Kept loaded for as long as the table's functions may be called.
    library: Library,
    pub functions: Functions,
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // The library stays loaded (as in the FMI 2.0 master): states may outlive us.
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

impl Fmu3 {
    /// Unzips `path` into a fresh temporary folder and loads its x86_64-linux binary.
    pub fn load(path: &Path) -> Result<Fmu3, LoadError3> {
        let (dir, info) = fmu_loader::unpack::<Fmi3, _>(path, "fmu3", ModelInfo3::parse)?;
        let binary = dir
            .join("binaries")
            .join(PLATFORM)
            .join(format!("{}.so", info.model_identifier));
        let binary_error = |e| LoadError3::Binary(binary.display().to_string(), e);
        let library = Library::open(&binary).map_err(binary_error)?;
        // SAFETY: the library just loaded is an FMI 3.0 binary; each symbol is bound
        // to the type of its FMI 3.0 declaration (fmi3FunctionTypes.h).
        let functions = unsafe { Self::bind(&library) }.map_err(binary_error)?;
        Ok(Fmu3 {
            info,
            dir,
            library,
            functions,
        })
    }

    /// Looks up the functions of [`Functions`].
    ///
    /// # Safety
    /// `library`'s `fmi3*` symbols must have the types of the FMI 3.0 headers.
    unsafe fn bind(library: &Library) -> Result<Functions, LibraryError> {
        macro_rules! bind {
            ($($name:ident),* $(,)?) => {
                // SAFETY: the type of each field is the function's type in the FMI
                // 3.0 headers, as the caller promises.
                Functions { $($name: unsafe { library.function(stringify!($name))? },)* }
            };
        }
        Ok(bind!(
            fmi3GetVersion,
            fmi3SetDebugLogging,
            fmi3InstantiateCoSimulation,
            fmi3InstantiateModelExchange,
            fmi3FreeInstance,
            fmi3EnterInitializationMode,
            fmi3ExitInitializationMode,
            fmi3EnterEventMode,
            fmi3Terminate,
            fmi3Reset,
            fmi3GetFloat64,
            fmi3SetFloat64,
            fmi3GetInt32,
            fmi3GetInt64,
            fmi3SetInt64,
            fmi3GetBoolean,
            fmi3SetBoolean,
            fmi3GetFloat32,
            fmi3GetFMUState,
            fmi3SetFMUState,
            fmi3FreeFMUState,
            fmi3SerializedFMUStateSize,
            fmi3SerializeFMUState,
            fmi3DeserializeFMUState,
            fmi3DoStep,
        ))
    }

    pub fn version(&self) -> String {
        // SAFETY: fmi3GetVersion returns a static C string.
        unsafe { CStr::from_ptr((self.functions.fmi3GetVersion)()) }
            .to_string_lossy()
            .into_owned()
    }

    /// Instantiates for Co-Simulation with the FMU's own token.
    pub fn instantiate(&self, name: &str) -> Result<Instance3<'_>, InstantiateError3> {
        let token = self.info.instantiation_token.clone();
        self.instantiate_with(name, &token, false)
    }

    /// Instantiates with the given token and eventModeUsed (for tests of refusals).
    pub fn instantiate_with(
        &self,
        name: &str,
        token: &str,
        event_mode_used: bool,
    ) -> Result<Instance3<'_>, InstantiateError3> {
        let log = Box::new(LogSink3::default());
        let c_name = CString::new(name)?;
        let c_token = CString::new(token)?;
        let resources = CString::new(self.dir.join("resources").to_string_lossy().as_bytes())?;
        // SAFETY: all strings are NUL-terminated and outlive the call; the log sink is
        // boxed and lives as long as the instance (it is dropped after fmi3FreeInstance).
        let inst = unsafe {
            (self.functions.fmi3InstantiateCoSimulation)(
                c_name.as_ptr(),
                c_token.as_ptr(),
                resources.as_ptr(),
                false,
                false,
                event_mode_used,
                false,
                std::ptr::null(),
                0,
                &*log as *const LogSink3 as *mut c_void,
                Some(log_message),
                std::ptr::null(),
            )
        };
        if inst.is_null() {
            return Err(InstantiateError3::Refused {
                function: "fmi3InstantiateCoSimulation",
                log: log.messages(),
            });
        }
        Ok(Instance3 {
            fmu: self,
            instance: inst,
            log,
        })
    }

    /// fmi3InstantiateModelExchange: NULL (with the logged reason) when the FMU does
    /// not declare Model Exchange.
    pub fn instantiate_model_exchange(&self, name: &str) -> Result<(), InstantiateError3> {
        let log = LogSink3::default();
        let c_name = CString::new(name)?;
        let c_token = CString::new(self.info.instantiation_token.as_str())?;
        // SAFETY: as in instantiate_with; the sink outlives the call and the instance.
        let inst = unsafe {
            (self.functions.fmi3InstantiateModelExchange)(
                c_name.as_ptr(),
                c_token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                &log as *const LogSink3 as *mut c_void,
                Some(log_message),
            )
        };
        if inst.is_null() {
            Err(InstantiateError3::Refused {
                function: "fmi3InstantiateModelExchange",
                log: log.messages(),
            })
        } else {
            // SAFETY: inst was returned by the FMU's instantiate function.
            unsafe { (self.functions.fmi3FreeInstance)(inst) };
            Ok(())
        }
    }

    /// Calls fmi3DoStep with a pointer to `fake` as the instance: a pointer that is
    /// readable but not an instance of this FMU (another FMU's, freed, or garbage).
    pub fn do_step_on_foreign_pointer(&self, fake: &mut [u64; 16]) -> Status {
        let (mut a, mut b, mut c, mut t) = (false, false, false, 0.0);
        // SAFETY: `fake` is 128 readable bytes, more than the FMU reads to check it.
        unsafe {
            (self.functions.fmi3DoStep)(
                fake.as_mut_ptr() as *mut c_void,
                0.0,
                1e-3,
                false,
                &mut a,
                &mut b,
                &mut c,
                &mut t,
            )
        }
    }
}

/// The fmi3LogMessageCallback of this master.
///
/// # Safety
/// `env` is null or a `LogSink3`; the strings are null or NUL-terminated.
unsafe extern "C" fn log_message(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the environment given to instantiate is null or a live LogSink3, the
    // strings null or NUL-terminated (the caller's promise).
    unsafe { LogSink3::push_from_c(env, status, category, message, |m| m) };
}

/// Why a get or set with more values than its buffer holds is not called.
#[cold]
fn beyond(n_values: usize, len: usize) -> String {
    format!("nValues {n_values} beyond the {len} values of the buffer (not called)")
}

#[cold]
fn at_most_16(n: usize) -> String {
    format!("at most 16 Booleans per call, not {n} (not called)")
}

/// The out-arguments of fmi3DoStep.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepResult {
    pub event_handling_needed: bool,
    pub terminate_simulation: bool,
    pub early_return: bool,
    pub last_successful_time: f64,
}

/// Methods `name(&mut self)` that call the function of the table named after them
/// with the instance as the only argument.
macro_rules! instance_calls {
    ($($method:ident: $function:ident;)*) => {$(
        pub fn $method(&mut self) -> Result<(), CallError3> {
            // SAFETY: a live instance of this FMU, the function's only argument.
            let s = unsafe { (self.f().$function)(self.instance) };
            self.check(stringify!($function), s)
        }
    )*};
}

/// Methods `name(&mut self, vrs, values)` that get or set one value per reference
/// through the function of the table named in `get_values(fmi3GetInt32, &mut [i32])`.
macro_rules! values {
    ($($(#[$doc:meta])* $method:ident: $via:ident($function:ident, $values:ty);)*) => {$(
        $(#[$doc])*
        pub fn $method(&mut self, vrs: &[u32], values: $values) -> Result<(), CallError3> {
            let f = self.f().$function;
            self.$via(stringify!($function), f, vrs, values)
        }
    )*};
}

/// One instance of a loaded FMI 3.0 FMU.
pub struct Instance3<'a> {
    pub fmu: &'a Fmu3,
    instance: Inst,
    pub log: Box<LogSink3>,
}

// SAFETY: an FMI instance may be used from another thread as long as calls are not
// concurrent, which &mut self guarantees.
unsafe impl Send for Instance3<'_> {}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        // SAFETY: the instance came from fmi3InstantiateCoSimulation and is freed once.
        unsafe { (self.fmu.functions.fmi3FreeInstance)(self.instance) };
    }
}

impl Instance3<'_> {
    /// Ok for fmi3OK and fmi3Warning; otherwise the error with what the FMU logged
    /// (built out of line: the per-step wrappers inline only the comparison).
    #[inline]
    fn check(&self, function: &'static str, status: Status) -> Result<(), CallError3> {
        if status == OK || status == WARNING {
            Ok(())
        } else {
            Err(self.call_error(function, status))
        }
    }

    #[cold]
    #[inline(never)]
    fn call_error(&self, function: &'static str, status: Status) -> CallError3 {
        CallError3 {
            status,
            function,
            log: self.log.messages(),
        }
    }

    /// A call refused before it reaches the FMU (arguments that would make it read
    /// or write past the caller's buffers), as an error status with the reason.
    #[cold]
    #[inline(never)]
    fn refusal(&self, function: &'static str, reason: String) -> CallError3 {
        CallError3 {
            status: ERROR,
            function,
            log: vec![reason],
        }
    }

    fn f(&self) -> &Functions {
        &self.fmu.functions
    }

    /// The fmi3Instance, for calls through [`RawFunctions`] (it stays owned here).
    pub fn raw_instance(&self) -> *mut c_void {
        self.instance
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), CallError3> {
        let Ok(owned) = categories
            .iter()
            .map(|c| CString::new(*c))
            .collect::<Result<Vec<_>, _>>()
        else {
            let message = "a category holds a NUL byte (not called)".to_string();
            return Err(self.refusal("fmi3SetDebugLogging", message));
        };
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: ptrs holds ptrs.len() C strings that outlive the call.
        let s =
            unsafe { (self.f().fmi3SetDebugLogging)(self.instance, on, ptrs.len(), ptrs.as_ptr()) };
        self.check("fmi3SetDebugLogging", s)
    }

    pub fn enter_initialization_mode(
        &mut self,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), CallError3> {
        // SAFETY: a live instance; scalar arguments.
        let s = unsafe {
            (self.f().fmi3EnterInitializationMode)(
                self.instance,
                false,
                0.0,
                start,
                stop.is_some(),
                stop.unwrap_or(0.0),
            )
        };
        self.check("fmi3EnterInitializationMode", s)
    }

    instance_calls! {
        exit_initialization_mode: fmi3ExitInitializationMode;
        enter_event_mode: fmi3EnterEventMode;
        terminate: fmi3Terminate;
        reset: fmi3Reset;
    }

    /// fmi3GetFloat64 with nValues = `out.len()`.
    #[inline]
    pub fn get_float64(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError3> {
        let n = out.len();
        self.get_float64_n(vrs, out, n)
    }

    /// fmi3GetFloat64 with the given nValues (at most `out.len()`, so that a wrong
    /// count cannot make the FMU write past the buffer even if it did not check it).
    #[inline]
    pub fn get_float64_n(
        &mut self,
        vrs: &[u32],
        out: &mut [f64],
        n_values: usize,
    ) -> Result<(), CallError3> {
        if n_values > out.len() {
            return Err(self.refusal("fmi3GetFloat64", beyond(n_values, out.len())));
        }
        // SAFETY: vrs and out hold at least the counts passed.
        let s = unsafe {
            (self.f().fmi3GetFloat64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                n_values,
            )
        };
        self.check("fmi3GetFloat64", s)
    }

    /// fmi3GetFloat64 with a null values pointer and the given nValues.
    pub fn get_float64_null(&mut self, vrs: &[u32], n_values: usize) -> Result<(), CallError3> {
        // SAFETY: a null values pointer is refused by a conforming FMU before any write
        // (this is what the test checks); vrs holds vrs.len() references.
        let s = unsafe {
            (self.f().fmi3GetFloat64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                std::ptr::null_mut(),
                n_values,
            )
        };
        self.check("fmi3GetFloat64", s)
    }

    #[inline]
    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CallError3> {
        let n = values.len();
        self.set_float64_n(vrs, values, n)
    }

    #[inline]
    pub fn set_float64_n(
        &mut self,
        vrs: &[u32],
        values: &[f64],
        n_values: usize,
    ) -> Result<(), CallError3> {
        if n_values > values.len() {
            return Err(self.refusal("fmi3SetFloat64", beyond(n_values, values.len())));
        }
        // SAFETY: vrs and values hold at least the counts passed.
        let s = unsafe {
            (self.f().fmi3SetFloat64)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                n_values,
            )
        };
        self.check("fmi3SetFloat64", s)
    }

    /// A get of one value per reference (`nValues` = `out.len()`) through `function`.
    fn get_values<T>(
        &mut self,
        name: &'static str,
        function: GetFn<T>,
        vrs: &[u32],
        out: &mut [T],
    ) -> Result<(), CallError3> {
        // SAFETY: a function of this FMU's table on a live instance; vrs and out hold
        // the counts passed.
        let s = unsafe {
            function(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                out.as_mut_ptr(),
                out.len(),
            )
        };
        self.check(name, s)
    }

    /// A set of one value per reference (`nValues` = `values.len()`) through `function`.
    fn set_values<T>(
        &mut self,
        name: &'static str,
        function: SetFn<T>,
        vrs: &[u32],
        values: &[T],
    ) -> Result<(), CallError3> {
        // SAFETY: a function of this FMU's table on a live instance; vrs and values
        // hold the counts passed.
        let s = unsafe {
            function(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check(name, s)
    }

    values! {
        get_int32: get_values(fmi3GetInt32, &mut [i32]);
        get_float32: get_values(fmi3GetFloat32, &mut [f32]);
        get_int64: get_values(fmi3GetInt64, &mut [i64]);
        set_int64: set_values(fmi3SetInt64, &[i64]);
    }

    /// fmi3GetBoolean into `bool`s, through bytes (at most 16 values: no allocation).
    #[inline]
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [bool]) -> Result<(), CallError3> {
        let mut bytes = [0u8; 16];
        if out.len() > bytes.len() {
            return Err(self.refusal("fmi3GetBoolean", at_most_16(out.len())));
        }
        // SAFETY: vrs holds vrs.len() references, bytes at least out.len() values.
        let s = unsafe {
            (self.f().fmi3GetBoolean)(
                self.instance,
                vrs.as_ptr(),
                vrs.len(),
                bytes.as_mut_ptr(),
                out.len(),
            )
        };
        self.check("fmi3GetBoolean", s)?;
        for (o, b) in out.iter_mut().zip(bytes) {
            *o = b != 0;
        }
        Ok(())
    }

    values! {
        /// fmi3SetBoolean from raw bytes (any non-zero byte is true).
        set_boolean_bytes: set_values(fmi3SetBoolean, &[u8]);
    }

    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<StepResult, (CallError3, StepResult)> {
        let mut r = StepResult::default();
        // SAFETY: the out pointers are live locals.
        let s = unsafe {
            (self.f().fmi3DoStep)(
                self.instance,
                t,
                h,
                false,
                &mut r.event_handling_needed,
                &mut r.terminate_simulation,
                &mut r.early_return,
                &mut r.last_successful_time,
            )
        };
        match self.check("fmi3DoStep", s) {
            Ok(()) => Ok(r),
            Err(e) => Err((e, r)),
        }
    }

    /// fmi3DoStep with null out-arguments (to check that they are refused).
    pub fn do_step_null_outputs(&mut self, t: f64, h: f64) -> Result<(), CallError3> {
        // SAFETY: null out pointers are refused by a conforming FMU before any write.
        let s = unsafe {
            (self.f().fmi3DoStep)(
                self.instance,
                t,
                h,
                false,
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
                std::ptr::null_mut(),
            )
        };
        self.check("fmi3DoStep", s)
    }

    /// Sets a value by its FMI 2.0 or FMI 3.0 name: `q0[2]` is element 2 of the
    /// array `q0`, `fault[1].kind` element 1 of `fault.kind`; other elements keep
    /// their start values (call before initialization). Enumerations take item names.
    pub fn set_by_name(&mut self, name: &str, value: &str) -> Result<(), Error3> {
        let bad_index = || VariableError3::BadIndex(name.to_string());
        let bad_value = |t: &str, expected| VariableError3::BadValue {
            name: name.to_string(),
            value: t.to_string(),
            expected,
        };
        let (array, element) = match name.find('[') {
            Some(open) => {
                let close = open + name[open..].find(']').ok_or_else(bad_index)?;
                let k: usize = name[open + 1..close].parse().map_err(|_| bad_index())?;
                (format!("{}{}", &name[..open], &name[close + 1..]), Some(k))
            }
            None => (name.to_string(), None),
        };
        let info = &self.fmu.info;
        let v = info.variable(&array)?.clone();
        let mut texts = if v.start.len() == v.len {
            v.start.clone()
        } else {
            vec![String::new(); v.len]
        };
        match element {
            Some(k) if (1..=v.len).contains(&k) => texts[k - 1] = value.to_string(),
            Some(index) => {
                return Err(VariableError3::OutOfRange {
                    name: name.to_string(),
                    array,
                    len: v.len,
                    index,
                }
                .into())
            }
            None => texts = vec![value.to_string(); v.len],
        }
        let vr = [v.value_reference];
        match v.kind.as_str() {
            "Float64" => {
                let xs = texts
                    .iter()
                    .map(|t| t.parse::<f64>().map_err(|_| bad_value(t, "a number")))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(self.set_float64(&vr, &xs)?)
            }
            "Boolean" => {
                let xs = texts
                    .iter()
                    .map(|t| match t.as_str() {
                        "true" | "1" => Ok(1u8),
                        "false" | "0" => Ok(0u8),
                        _ => Err(bad_value(t, "a Boolean")),
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(self.set_boolean_bytes(&vr, &xs)?)
            }
            "Enumeration" => {
                let items = v
                    .declared_type
                    .as_ref()
                    .and_then(|t| info.enumerations.get(t))
                    .ok_or_else(|| VariableError3::NoEnumerationType(name.to_string()))?;
                let xs = texts
                    .iter()
                    .map(|t| {
                        items
                            .get(t)
                            .copied()
                            .or_else(|| t.parse().ok())
                            .ok_or_else(|| bad_value(t, "an item"))
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(self.set_int64(&vr, &xs)?)
            }
            other => Err(VariableError3::NotSettable {
                name: name.to_string(),
                kind: other.to_string(),
            }
            .into()),
        }
    }

    /// An FMU state taken now (freed when dropped).
    pub fn get_state(&mut self) -> Result<State3, CallError3> {
        let mut p = std::ptr::null_mut();
        // SAFETY: p is a live local; a null *p asks for a new state.
        let s = unsafe { (self.f().fmi3GetFMUState)(self.instance, &mut p) };
        self.check("fmi3GetFMUState", s)?;
        Ok(State3 { state: p })
    }

    /// Restores a state of this instance.
    pub fn set_state(&mut self, state: &State3) -> Result<(), CallError3> {
        // SAFETY: the state came from fmi3GetFMUState or fmi3DeserializeFMUState.
        let s = unsafe { (self.f().fmi3SetFMUState)(self.instance, state.state) };
        self.check("fmi3SetFMUState", s)
    }

    pub fn serialize(&mut self, state: &State3) -> Result<Vec<u8>, CallError3> {
        let mut size = 0usize;
        // SAFETY: the state is live; size a local.
        let s =
            unsafe { (self.f().fmi3SerializedFMUStateSize)(self.instance, state.state, &mut size) };
        self.check("fmi3SerializedFMUStateSize", s)?;
        let mut bytes = vec![0u8; size];
        // SAFETY: bytes holds size bytes.
        let s = unsafe {
            (self.f().fmi3SerializeFMUState)(self.instance, state.state, bytes.as_mut_ptr(), size)
        };
        self.check("fmi3SerializeFMUState", s)?;
        Ok(bytes)
    }

    /// fmi3FreeFMUState.
    pub fn free_state(&mut self, mut state: State3) -> Result<(), CallError3> {
        // SAFETY: the state came from this instance and is freed once (it is moved in).
        let s = unsafe { (self.f().fmi3FreeFMUState)(self.instance, &mut state.state) };
        self.check("fmi3FreeFMUState", s)
    }

    pub fn deserialize(&mut self, bytes: &[u8]) -> Result<State3, CallError3> {
        let mut p = std::ptr::null_mut();
        // SAFETY: bytes holds bytes.len() bytes; p a live local.
        let s = unsafe {
            (self.f().fmi3DeserializeFMUState)(self.instance, bytes.as_ptr(), bytes.len(), &mut p)
        };
        self.check("fmi3DeserializeFMUState", s)?;
        Ok(State3 { state: p })
    }
}

/// An FMU state of an instance; give it back with [`Instance3::free_state`].
pub struct State3 {
    state: *mut c_void,
}
