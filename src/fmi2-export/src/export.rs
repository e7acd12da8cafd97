//! The macros that turn the generic entry points of [`crate::ffi`] and [`crate::me`]
//! into the C functions of one model, generated from the one list of the FMI 2.0
//! functions (`fmi2_sys::with_fmi2_functions!`): the signatures are written only there.
//!
//! - [`crate::export_fmi2!`]: the `#[no_mangle]` symbols of a model's cdylib;
//! - [`crate::fmi2_in_process!`]: the same functions without symbols, as a
//!   `fmi2_sys::Functions` table, for a model linked into the calling process
//!   (the fuzzers, the allocation counts).
//!
//! A Co-Simulation model gets the common and Co-Simulation functions; a model also
//! exported for Model Exchange (`, model_exchange`: a [`crate::ContinuousModel`]) the
//! Model Exchange functions too, and a description that declares both interfaces. A
//! Co-Simulation-only binary does not export the Model Exchange functions: importers
//! bind them only for an FMU whose description declares Model Exchange.

/// Stamps out the FMI 2.0 symbols for one model type. Use once, in the model's cdylib
/// crate: `fmi2_export::export_fmi2!(MyModel);` for Co-Simulation,
/// `fmi2_export::export_fmi2!(MyModel, model_exchange);` for Co-Simulation and Model
/// Exchange in the same binary.
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        mod __fmi2_exports {
            use super::*;
            $crate::__fmi2_entry_points!($model, no_mangle, co_simulation_only);
        }
    };
    ($model:ty, model_exchange) => {
        mod __fmi2_exports {
            use super::*;
            $crate::__fmi2_entry_points!($model, no_mangle, model_exchange);
        }
    };
}

/// The FMI 2.0 functions of one model in a module of the calling crate, without
/// exported symbols: `fmi2_export::fmi2_in_process!(pub mod puma = MyModel);` gives
/// `puma::functions() -> fmi2_sys::Functions` and `puma::description()`; with
/// `, model_exchange` also `puma::model_exchange_functions()`.
#[macro_export]
macro_rules! fmi2_in_process {
    ($vis:vis mod $module:ident = $model:ty) => {
        $vis mod $module {
            use super::*;
            $crate::__fmi2_entry_points!($model, in_process, co_simulation_only);
        }
    };
    ($vis:vis mod $module:ident = $model:ty, model_exchange) => {
        $vis mod $module {
            use super::*;
            $crate::__fmi2_entry_points!($model, in_process, model_exchange);
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_entry_points {
    ($model:ty, $mode:ident, $interfaces:ident) => {
        type M = $model;

        fn build_description() -> $crate::Description {
            $crate::__fmi2_description!($interfaces)
                .expect("the model definition is checked by the model's tests")
        }
        // `description()`: built on first use, freed when the binary is unloaded.
        $crate::fmi_export::description_cache!($crate::Description, build_description);

        $crate::sys::with_fmi2_functions!($crate::__fmi2_entry_point; $mode $interfaces);

        /// The common and Co-Simulation functions as a table.
        #[allow(dead_code)]
        pub fn functions() -> $crate::sys::Functions {
            $crate::sys::with_fmi2_functions!($crate::__fmi2_table)
        }
        $crate::__fmi2_model_exchange_table!($interfaces);
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_description {
    (co_simulation_only) => {
        $crate::Description::new(<M as $crate::Model>::definition())
    };
    (model_exchange) => {
        $crate::Description::with_model_exchange(
            <M as $crate::Model>::definition(),
            <M as $crate::ContinuousModel>::continuous_states(),
        )
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_model_exchange_table {
    (co_simulation_only) => {};
    (model_exchange) => {
        /// The Model Exchange functions as a table.
        #[allow(dead_code)]
        pub fn model_exchange_functions() -> $crate::sys::ModelExchangeFunctions {
            $crate::sys::with_fmi2_functions!($crate::__fmi2_table; model_exchange)
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_table {
    (
        common { $($c:ident as $cr:ident ($($ca:ident : $ct:ty),*) -> $cret:ty;)* }
        model_exchange { $($m:ident as $mr:ident ($($ma:ident : $mt:ty),*) -> $mret:ty;)* }
        co_simulation { $($s:ident as $sr:ident ($($sa:ident : $st:ty),*) -> $sret:ty;)* }
    ) => {
        $crate::sys::Functions { $($c,)* $($s,)* }
    };
    (
        model_exchange
        common { $($c:ident as $cr:ident ($($ca:ident : $ct:ty),*) -> $cret:ty;)* }
        model_exchange { $($m:ident as $mr:ident ($($ma:ident : $mt:ty),*) -> $mret:ty;)* }
        co_simulation { $($s:ident as $sr:ident ($($sa:ident : $st:ty),*) -> $sret:ty;)* }
    ) => {
        $crate::sys::ModelExchangeFunctions { $($m,)* }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_entry_point {
    (
        $mode:ident $interfaces:ident
        common { $($c:ident as $cr:ident ($($ca:ident : $ct:ty),*) -> $cret:ty;)* }
        model_exchange { $($m:ident as $mr:ident ($($ma:ident : $mt:ty),*) -> $mret:ty;)* }
        co_simulation { $($s:ident as $sr:ident ($($sa:ident : $st:ty),*) -> $sret:ty;)* }
    ) => {
        $(
            $crate::__fmi2_function!(
                $mode $c ($($ca: $ct),*) -> $cret { $crate::__fmi2_body!($interfaces $c $cr ($($ca),*)) }
            );
        )*
        $(
            $crate::__fmi2_function!(
                $mode $s ($($sa: $st),*) -> $sret { $crate::__fmi2_body!($interfaces $s $sr ($($sa),*)) }
            );
        )*
        $crate::__fmi2_model_exchange_entry_points!(
            $mode $interfaces $($m as $mr ($($ma : $mt),*) -> $mret;)*
        );
    };
}

/// The Model Exchange functions: none for a Co-Simulation-only model.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_model_exchange_entry_points {
    ($mode:ident co_simulation_only $($rest:tt)*) => {};
    ($mode:ident model_exchange $($m:ident as $mr:ident ($($ma:ident : $mt:ty),*) -> $mret:ty;)*) => {
        $(
            $crate::__fmi2_function!($mode $m ($($ma: $mt),*) -> $mret { $crate::me::$mr::<M>($($ma),*) });
        )*
    };
}

/// One C function, exported as a symbol or not.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_function {
    (no_mangle $name:ident ($($arg:ident : $ty:ty),*) -> $ret:ty $body:block) => {
        #[no_mangle]
        #[allow(unused_variables, clippy::too_many_arguments, clippy::unused_unit)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret $body
    };
    (in_process $name:ident ($($arg:ident : $ty:ty),*) -> $ret:ty $body:block) => {
        #[allow(unused_variables, clippy::too_many_arguments, clippy::unused_unit)]
        pub unsafe extern "C" fn $name($($arg: $ty),*) -> $ret $body
    };
}

/// The body of one common or Co-Simulation entry point: the generic function of
/// [`crate::ffi`] of the same name for the model `M`, with the C arguments; the
/// exceptions by name.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_body {
    ($interfaces:ident fmi2GetTypesPlatform $rust:ident ()) => {
        $crate::ffi::TYPES_PLATFORM.as_ptr()
    };
    ($interfaces:ident fmi2GetVersion $rust:ident ()) => {
        $crate::ffi::VERSION.as_ptr()
    };
    ($interfaces:ident fmi2Instantiate $rust:ident ($($arg:ident),*)) => {
        $crate::ffi::instantiate::<M>(description, $($arg),*)
    };
    // A Model Exchange instance leaves initialization through the model's checks of
    // what Model Exchange cannot do, into event mode.
    (model_exchange fmi2ExitInitializationMode $rust:ident ($($arg:ident),*)) => {
        $crate::me::exit_initialization_mode::<M>($($arg),*)
    };
    // Declared unsupported (canProvideDirectionalDerivative, canInterpolateInputs,
    // maxOutputDerivativeOrder are false / 0): only the instance is looked at.
    ($interfaces:ident fmi2GetDirectionalDerivative $rust:ident ($c:ident $(, $arg:ident)*)) => {
        $crate::ffi::$rust::<M>($c)
    };
    ($interfaces:ident fmi2SetRealInputDerivatives $rust:ident ($c:ident $(, $arg:ident)*)) => {
        $crate::ffi::$rust::<M>($c)
    };
    ($interfaces:ident fmi2GetRealOutputDerivatives $rust:ident ($c:ident $(, $arg:ident)*)) => {
        $crate::ffi::$rust::<M>($c)
    };
    ($interfaces:ident $name:ident $rust:ident ($($arg:ident),*)) => {
        $crate::ffi::$rust::<M>($($arg),*)
    };
}
