//! The macros that turn the generic entry points of [`crate::ffi`] into the C
//! functions of one model, generated from the one list of the FMI 2.0 functions
//! (`fmi2_sys::with_fmi2_functions!`): the signatures are written only there.
//!
//! - [`crate::export_fmi2!`]: the `#[no_mangle]` symbols of a model's cdylib;
//! - [`crate::fmi2_in_process!`]: the same functions without symbols, as a
//!   `fmi2_sys::Functions` table, for a model linked into the calling process
//!   (the fuzzers, the allocation counts).

/// Stamps out all FMI 2.0 Co-Simulation symbols for one model type. Use once, in
/// the model's cdylib crate: `fmi2_export::export_fmi2!(MyModel);`
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod __fmi2_exports {
            use super::*;
            $crate::__fmi2_entry_points!($model, no_mangle);
        }
    };
}

/// The FMI 2.0 functions of one model in a module of the calling crate, without
/// exported symbols: `fmi2_export::fmi2_in_process!(pub mod puma = MyModel);` gives
/// `puma::functions() -> fmi2_sys::Functions` and `puma::description()`.
#[macro_export]
macro_rules! fmi2_in_process {
    ($vis:vis mod $module:ident = $model:ty) => {
        $vis mod $module {
            use super::*;
            $crate::__fmi2_entry_points!($model, in_process);
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_entry_points {
    ($model:ty, $mode:ident) => {
        type M = $model;

        fn build_description() -> $crate::Description {
            $crate::Description::new(<M as $crate::Model>::definition())
                .expect("the model definition is checked by the model's tests")
        }
        // `description()`: built on first use, freed when the binary is unloaded.
        $crate::description_cache!($crate::Description, build_description);

        $crate::sys::with_fmi2_functions!($crate::__fmi2_entry_point; $mode);

        /// These functions as a table.
        #[allow(dead_code)]
        pub fn functions() -> $crate::sys::Functions {
            $crate::sys::with_fmi2_functions!($crate::__fmi2_table)
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_table {
    ($($name:ident as $rust:ident ($($arg:ident : $ty:ty),*) -> $ret:ty;)*) => {
        $crate::sys::Functions { $($name,)* }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_entry_point {
    (no_mangle $($name:ident as $rust:ident ($($arg:ident : $ty:ty),*) -> $ret:ty;)*) => {
        $(
            #[no_mangle]
            #[allow(unused_variables, clippy::too_many_arguments, clippy::unused_unit)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                $crate::__fmi2_body!($name $rust ($($arg),*))
            }
        )*
    };
    (in_process $($name:ident as $rust:ident ($($arg:ident : $ty:ty),*) -> $ret:ty;)*) => {
        $(
            #[allow(unused_variables, clippy::too_many_arguments, clippy::unused_unit)]
            pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret {
                $crate::__fmi2_body!($name $rust ($($arg),*))
            }
        )*
    };
}

/// The body of one entry point: the generic function of [`crate::ffi`] of the same
/// name for the model `M`, with the C arguments; the exceptions by name.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_body {
    (fmi2GetTypesPlatform $rust:ident ()) => {
        $crate::ffi::TYPES_PLATFORM.as_ptr()
    };
    (fmi2GetVersion $rust:ident ()) => {
        $crate::ffi::VERSION.as_ptr()
    };
    (fmi2Instantiate $rust:ident ($($arg:ident),*)) => {
        $crate::ffi::instantiate::<M>(description, $($arg),*)
    };
    // Declared unsupported (canProvideDirectionalDerivative, canInterpolateInputs,
    // maxOutputDerivativeOrder are false / 0): only the instance is looked at.
    (fmi2GetDirectionalDerivative $rust:ident ($c:ident $(, $arg:ident)*)) => {
        $crate::ffi::$rust::<M>($c)
    };
    (fmi2SetRealInputDerivatives $rust:ident ($c:ident $(, $arg:ident)*)) => {
        $crate::ffi::$rust::<M>($c)
    };
    (fmi2GetRealOutputDerivatives $rust:ident ($c:ident $(, $arg:ident)*)) => {
        $crate::ffi::$rust::<M>($c)
    };
    ($name:ident $rust:ident ($($arg:ident),*)) => {
        $crate::ffi::$rust::<M>($($arg),*)
    };
}
