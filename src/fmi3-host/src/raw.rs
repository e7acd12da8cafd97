//! Every function of an FMI 3.0 binary as a raw table ([`RawFunctions`]), for a master
//! that calls them all, with any arguments (the conformance suite's hostile calls),
//! and unloading the binary ([`Fmu3::unload`]).
//!
//! [`crate::Functions`] holds what a well-behaved master needs; this table adds Model
//! Exchange, the families without variables, clocks, dependencies and the other
//! functions an FMU must refuse cleanly. Each function has its number in
//! [`RawFunction`], the order of the list below (the table of section 2.3 of the
//! standard, grouped as in `fmi3FunctionTypes.h`).

use crate::Fmu3;
use fmu_loader::{Library, LibraryError};
use std::ffi::{c_char, c_int, c_void};

type Inst = *mut c_void;
type Vr = u32;
type Status = c_int;
/// fmi3LogMessageCallback.
type LogCallback = unsafe extern "C" fn(*mut c_void, c_int, *const c_char, *const c_char);

macro_rules! raw_functions {
    ($($name:ident: fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// The C functions of an FMI 3.0 binary, typed as in `fmi3FunctionTypes.h`
        /// (`fmi3Boolean` arrays as bytes, by-value `fmi3Boolean` as C `bool`).
        #[allow(non_snake_case)]
        pub struct RawFunctions {
            $(pub $name: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)*
        }

        /// The functions of [`RawFunctions`] by number.
        #[allow(non_camel_case_types)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        #[repr(usize)]
        pub enum RawFunction {
            $($name,)*
        }

        /// The names of [`RawFunction`], in its order.
        pub const RAW_FUNCTION_NAMES: &[&str] = &[$(stringify!($name)),*];

        impl RawFunction {
            /// Every function, in order.
            pub const ALL: &'static [RawFunction] = &[$(RawFunction::$name),*];
            pub fn name(self) -> &'static str {
                RAW_FUNCTION_NAMES[self as usize]
            }
        }

        impl RawFunctions {
            /// # Safety
            /// `library`'s `fmi3*` symbols must have the types of the FMI 3.0 headers.
            unsafe fn bind(library: &Library) -> Result<Self, LibraryError> {
                Ok(RawFunctions {
                    // SAFETY: the type of each field is the function's type in the
                    // FMI 3.0 headers, as the caller promises.
                    $($name: unsafe { library.function(stringify!($name))? },)*
                })
            }
        }
    };
}

raw_functions! {
    fmi3GetVersion: fn() -> *const c_char;
    fmi3SetDebugLogging: fn(Inst, bool, usize, *const *const c_char) -> Status;
    fmi3InstantiateModelExchange: fn(*const c_char, *const c_char, *const c_char, bool, bool, *mut c_void, Option<LogCallback>) -> Inst;
    fmi3InstantiateCoSimulation: fn(*const c_char, *const c_char, *const c_char, bool, bool, bool, bool, *const Vr, usize, *mut c_void, Option<LogCallback>, *const c_void) -> Inst;
    fmi3InstantiateScheduledExecution: fn(*const c_char, *const c_char, *const c_char, bool, bool, *mut c_void, Option<LogCallback>, *const c_void, *const c_void, *const c_void) -> Inst;
    fmi3FreeInstance: fn(Inst);
    fmi3EnterInitializationMode: fn(Inst, bool, f64, f64, bool, f64) -> Status;
    fmi3ExitInitializationMode: fn(Inst) -> Status;
    fmi3EnterEventMode: fn(Inst) -> Status;
    fmi3Terminate: fn(Inst) -> Status;
    fmi3Reset: fn(Inst) -> Status;
    fmi3GetFloat32: fn(Inst, *const Vr, usize, *mut f32, usize) -> Status;
    fmi3GetFloat64: fn(Inst, *const Vr, usize, *mut f64, usize) -> Status;
    fmi3GetInt8: fn(Inst, *const Vr, usize, *mut i8, usize) -> Status;
    fmi3GetUInt8: fn(Inst, *const Vr, usize, *mut u8, usize) -> Status;
    fmi3GetInt16: fn(Inst, *const Vr, usize, *mut i16, usize) -> Status;
    fmi3GetUInt16: fn(Inst, *const Vr, usize, *mut u16, usize) -> Status;
    fmi3GetInt32: fn(Inst, *const Vr, usize, *mut i32, usize) -> Status;
    fmi3GetUInt32: fn(Inst, *const Vr, usize, *mut u32, usize) -> Status;
    fmi3GetInt64: fn(Inst, *const Vr, usize, *mut i64, usize) -> Status;
    fmi3GetUInt64: fn(Inst, *const Vr, usize, *mut u64, usize) -> Status;
    fmi3GetBoolean: fn(Inst, *const Vr, usize, *mut u8, usize) -> Status;
    fmi3GetString: fn(Inst, *const Vr, usize, *mut *const c_char, usize) -> Status;
    fmi3GetBinary: fn(Inst, *const Vr, usize, *mut usize, *mut *const u8, usize) -> Status;
    fmi3GetClock: fn(Inst, *const Vr, usize, *mut bool) -> Status;
    fmi3SetFloat32: fn(Inst, *const Vr, usize, *const f32, usize) -> Status;
    fmi3SetFloat64: fn(Inst, *const Vr, usize, *const f64, usize) -> Status;
    fmi3SetInt8: fn(Inst, *const Vr, usize, *const i8, usize) -> Status;
    fmi3SetUInt8: fn(Inst, *const Vr, usize, *const u8, usize) -> Status;
    fmi3SetInt16: fn(Inst, *const Vr, usize, *const i16, usize) -> Status;
    fmi3SetUInt16: fn(Inst, *const Vr, usize, *const u16, usize) -> Status;
    fmi3SetInt32: fn(Inst, *const Vr, usize, *const i32, usize) -> Status;
    fmi3SetUInt32: fn(Inst, *const Vr, usize, *const u32, usize) -> Status;
    fmi3SetInt64: fn(Inst, *const Vr, usize, *const i64, usize) -> Status;
    fmi3SetUInt64: fn(Inst, *const Vr, usize, *const u64, usize) -> Status;
    fmi3SetBoolean: fn(Inst, *const Vr, usize, *const u8, usize) -> Status;
    fmi3SetString: fn(Inst, *const Vr, usize, *const *const c_char, usize) -> Status;
    fmi3SetBinary: fn(Inst, *const Vr, usize, *const usize, *const *const u8, usize) -> Status;
    fmi3SetClock: fn(Inst, *const Vr, usize, *const bool) -> Status;
    fmi3GetNumberOfVariableDependencies: fn(Inst, Vr, *mut usize) -> Status;
    fmi3GetVariableDependencies: fn(Inst, Vr, *mut usize, *mut Vr, *mut usize, *mut c_int, usize) -> Status;
    fmi3GetFMUState: fn(Inst, *mut *mut c_void) -> Status;
    fmi3SetFMUState: fn(Inst, *mut c_void) -> Status;
    fmi3FreeFMUState: fn(Inst, *mut *mut c_void) -> Status;
    fmi3SerializedFMUStateSize: fn(Inst, *mut c_void, *mut usize) -> Status;
    fmi3SerializeFMUState: fn(Inst, *mut c_void, *mut u8, usize) -> Status;
    fmi3DeserializeFMUState: fn(Inst, *const u8, usize, *mut *mut c_void) -> Status;
    fmi3GetDirectionalDerivative: fn(Inst, *const Vr, usize, *const Vr, usize, *const f64, usize, *mut f64, usize) -> Status;
    fmi3GetAdjointDerivative: fn(Inst, *const Vr, usize, *const Vr, usize, *const f64, usize, *mut f64, usize) -> Status;
    fmi3EnterConfigurationMode: fn(Inst) -> Status;
    fmi3ExitConfigurationMode: fn(Inst) -> Status;
    fmi3GetIntervalDecimal: fn(Inst, *const Vr, usize, *mut f64, *mut c_int) -> Status;
    fmi3GetIntervalFraction: fn(Inst, *const Vr, usize, *mut u64, *mut u64, *mut c_int) -> Status;
    fmi3GetShiftDecimal: fn(Inst, *const Vr, usize, *mut f64) -> Status;
    fmi3GetShiftFraction: fn(Inst, *const Vr, usize, *mut u64, *mut u64) -> Status;
    fmi3SetIntervalDecimal: fn(Inst, *const Vr, usize, *const f64) -> Status;
    fmi3SetIntervalFraction: fn(Inst, *const Vr, usize, *const u64, *const u64) -> Status;
    fmi3SetShiftDecimal: fn(Inst, *const Vr, usize, *const f64) -> Status;
    fmi3SetShiftFraction: fn(Inst, *const Vr, usize, *const u64, *const u64) -> Status;
    fmi3EvaluateDiscreteStates: fn(Inst) -> Status;
    fmi3UpdateDiscreteStates: fn(Inst, *mut bool, *mut bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status;
    fmi3EnterContinuousTimeMode: fn(Inst) -> Status;
    fmi3CompletedIntegratorStep: fn(Inst, bool, *mut bool, *mut bool) -> Status;
    fmi3SetTime: fn(Inst, f64) -> Status;
    fmi3SetContinuousStates: fn(Inst, *const f64, usize) -> Status;
    fmi3GetContinuousStateDerivatives: fn(Inst, *mut f64, usize) -> Status;
    fmi3GetEventIndicators: fn(Inst, *mut f64, usize) -> Status;
    fmi3GetContinuousStates: fn(Inst, *mut f64, usize) -> Status;
    fmi3GetNominalsOfContinuousStates: fn(Inst, *mut f64, usize) -> Status;
    fmi3GetNumberOfEventIndicators: fn(Inst, *mut usize) -> Status;
    fmi3GetNumberOfContinuousStates: fn(Inst, *mut usize) -> Status;
    fmi3EnterStepMode: fn(Inst) -> Status;
    fmi3GetOutputDerivatives: fn(Inst, *const Vr, usize, *const i32, *mut f64, usize) -> Status;
    fmi3DoStep: fn(Inst, f64, f64, bool, *mut bool, *mut bool, *mut bool, *mut f64) -> Status;
    fmi3ActivateModelPartition: fn(Inst, Vr, f64) -> Status;
}

impl Fmu3 {
    /// All functions of the binary (the library stays loaded as long as `self`).
    pub fn raw_functions(&self) -> Result<RawFunctions, LibraryError> {
        // SAFETY: the library is the FMU's FMI 3.0 binary; each symbol is bound to its
        // FMI 3.0 type.
        unsafe { RawFunctions::bind(&self.library) }
    }

    /// Unloads the binary (`dlclose`) and removes the extracted files, as a master that
    /// loads the FMU for each run does; every instance is gone (they borrow the
    /// `Fmu3`). Returns whether the library left the process.
    pub fn unload(self) -> Result<bool, LibraryError> {
        // SAFETY: `self` is consumed, so no instance of it is alive (they borrow it)
        // and its function tables go with it (a `RawFunctions` taken from it must not
        // be called afterwards, as the caller of `raw_functions` knows): nothing of the
        // library is called afterwards, and it is closed once.
        let left = unsafe { self.library.close() }?;
        drop(self); // removes the extracted files
        Ok(left)
    }
}
