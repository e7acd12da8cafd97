//! The FMI 2.0 FMU under test, and the legal runs the tests compare (a clean run
//! before and after the adversarial sequences, runs in threads).

use super::computed;
use crate::adversary::recorder::Recorder;
use crate::adversary::report::{run_ok, RunError, Status};
use crate::adversary::rules::{Foreign, StepRules};
use fmi2_export::ffi::Fmi2CallbackFunctions;
use fmi2_export::{Causality, Description, Store, Variable};
use fmi2_host::{calloc_callback, free_callback, Functions};
use std::ffi::{c_char, c_int, c_void, CString};
use std::ptr::{null, null_mut};

/// What the driver needs of one FMU.
pub struct Target<'a> {
    pub functions: &'a Functions,
    pub guid: String,
    /// The model's variables (the source of its modelDescription.xml).
    pub description: Description,
    pub resource_uri: String,
    /// Another FMU's state, serialized state and GUID.
    pub foreign: Foreign,
    /// The model's own rules for a step.
    pub rules: StepRules,
}

/// Calls `f.name(args)` and turns a status other than OK into a [`RunError`]
/// naming the function (at time `at`) with the last message of `log`.
macro_rules! call {
    ($log:expr, $at:expr, $f:ident.$name:ident($($arg:expr),* $(,)?)) => {
        run_ok(Status::from(($f.$name)($($arg),*)), "fmi2", stringify!($name), $at, $log)
    };
}

impl<'a> Target<'a> {
    /// The target for `functions` of the FMU described by `description` (a
    /// `Description`, or an `fmu_build::FmuSpec`), with nothing foreign yet.
    pub fn new(
        functions: &'a Functions,
        description: impl Into<Description>,
        resource_uri: String,
    ) -> Self {
        let description: Description = description.into();
        Target {
            functions,
            guid: description.guid.clone(),
            rules: StepRules::of(description.definition.model_identifier),
            description,
            resource_uri,
            foreign: Foreign::default(),
        }
    }

    /// Parameters of run `k` of the thread tests (FMI 2.0 names, which
    /// [`crate::adversary::fmi3::Target3::element`] takes too): different for every
    /// `k`, each a change the model's results show.
    pub fn run_parameters(model_identifier: &str, k: usize) -> Vec<(&'static str, f64)> {
        let x = k as f64;
        if model_identifier == "Puma560" {
            vec![
                ("q0[1]", 0.1 * x),
                ("qd0[2]", -0.05 * x),
                ("max_step", 1e-3 / (1.0 + (k % 3) as f64)),
            ]
        } else {
            vec![
                ("K1", 5.0 + x),
                ("filter_time", 0.01 + 0.005 * x),
                ("omega", 0.5 + 0.1 * x),
            ]
        }
    }

    /// The input every reference run gives Real input `j` at time `t`.
    pub fn reference_input(j: usize, t: f64) -> f64 {
        (1.0 + j as f64) * (0.7 * t + j as f64).sin()
    }

    /// A short legal run on a new instance: start values, `steps` steps of 1 ms
    /// with [`Target::reference_input`], all computed Reals and Booleans after each
    /// step, as bits. Runs of the same binary must give the same bits.
    pub fn reference_run(&self, steps: usize) -> Result<Vec<u64>, RunError> {
        self.run(&[], steps)
    }

    fn guid_c(&self) -> Result<CString, RunError> {
        CString::new(self.guid.as_str()).map_err(|_| RunError::Nul(self.guid.clone()))
    }

    /// A legal run on a new instance with the Real parameters `params` (by name)
    /// set before initialization; otherwise as [`Target::reference_run`].
    pub fn run(&self, params: &[(&str, f64)], steps: usize) -> Result<Vec<u64>, RunError> {
        let f = self.functions;
        let log = Box::new(Recorder::default());
        let callbacks = Box::new(log.callbacks());
        let guid = self.guid_c()?;
        // SAFETY: valid arguments; the callbacks outlive the instance.
        let c = unsafe {
            (f.fmi2Instantiate)(
                c"reference".as_ptr(),
                1,
                guid.as_ptr(),
                null(),
                &*callbacks,
                0,
                0,
            )
        };
        if c.is_null() {
            return Err(RunError::Instantiate {
                function: "fmi2Instantiate",
            });
        }
        // SAFETY: FMI calls in the calling sequence on the live instance `c`.
        let result = (|| unsafe {
            for (name, x) in params {
                let v = self
                    .description
                    .by_name(name)
                    .ok_or_else(|| RunError::NoVariable(name.to_string()))?;
                call!(&log, None, f.fmi2SetReal(c, &v.value_reference, 1, x))?;
            }
            call!(&log, None, f.fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0))?;
            call!(&log, None, f.fmi2EnterInitializationMode(c))?;
            call!(&log, None, f.fmi2ExitInitializationMode(c))?;
            let out = self.drive_logged(c, 0.0, steps, &log)?;
            call!(&log, None, f.fmi2Terminate(c))?;
            Ok(out)
        })();
        // SAFETY: freed once.
        unsafe { (f.fmi2FreeInstance)(c) };
        result
    }

    /// Steps instance `c` (of this FMU, stepping) `steps` times by 1 ms from `t0`
    /// with [`Target::reference_input`]; all computed Reals and Booleans after each
    /// step, as bits.
    ///
    /// # Safety
    /// `c` is an instance of this FMU made by its fmi2Instantiate and not freed.
    pub unsafe fn drive(
        &self,
        c: *mut c_void,
        t0: f64,
        steps: usize,
    ) -> Result<Vec<u64>, RunError> {
        self.drive_logged(c, t0, steps, &Recorder::default())
    }

    unsafe fn drive_logged(
        &self,
        c: *mut c_void,
        t0: f64,
        steps: usize,
        log: &Recorder,
    ) -> Result<Vec<u64>, RunError> {
        let f = self.functions;
        let vars = &self.description.definition.variables;
        let select = |pick: &dyn Fn(&Variable) -> bool| -> Vec<u32> {
            vars.iter()
                .filter(|v| pick(v))
                .map(|v| v.value_reference)
                .collect()
        };
        let inputs = select(&|v| v.causality == Causality::Input && v.ty.store() == Store::Real);
        let reals = select(&|v| computed(v) && v.ty.store() == Store::Real);
        let bools = select(&|v| computed(v) && v.ty.store() == Store::Boolean);
        let h = 1e-3;
        let mut out = Vec::with_capacity(steps * (reals.len() + bools.len()));
        let mut y = vec![0.0; reals.len()];
        let mut b = vec![0 as c_int; bools.len()];
        for k in 0..steps {
            let t = t0 + k as f64 * h;
            let u: Vec<f64> = (0..inputs.len())
                .map(|j| Self::reference_input(j, t))
                .collect();
            let at = Some(t);
            call!(
                log,
                at,
                f.fmi2SetReal(c, inputs.as_ptr(), inputs.len(), u.as_ptr())
            )?;
            call!(log, at, f.fmi2DoStep(c, t, h, 1))?;
            call!(
                log,
                at,
                f.fmi2GetReal(c, reals.as_ptr(), reals.len(), y.as_mut_ptr())
            )?;
            call!(
                log,
                at,
                f.fmi2GetBoolean(c, bools.as_ptr(), bools.len(), b.as_mut_ptr())
            )?;
            out.extend(y.iter().map(|x| x.to_bits()));
            out.extend(b.iter().map(|x| *x as u64));
        }
        Ok(out)
    }

    /// A state of this FMU taken after a few steps, and its serialized bytes (to
    /// give another FMU's driver as foreign). The state stays allocated.
    pub fn sample_state(&self) -> Result<(*mut c_void, Vec<u8>), RunError> {
        let f = self.functions;
        let guid = self.guid_c()?;
        let callbacks = Fmi2CallbackFunctions {
            logger: None,
            allocate_memory: Some(calloc_callback),
            free_memory: Some(free_callback),
            step_finished: None,
            component_environment: null_mut(),
        };
        let log = Recorder::default();
        // SAFETY: FMI calls in the calling sequence on the live instance `c`.
        unsafe {
            let c = (f.fmi2Instantiate)(
                c"sample".as_ptr(),
                1,
                guid.as_ptr(),
                null(),
                &callbacks,
                0,
                0,
            );
            if c.is_null() {
                return Err(RunError::Instantiate {
                    function: "fmi2Instantiate",
                });
            }
            let result = (|| {
                let mut s = null_mut();
                let mut size = 0usize;
                call!(&log, None, f.fmi2EnterInitializationMode(c))?;
                call!(&log, None, f.fmi2ExitInitializationMode(c))?;
                call!(&log, None, f.fmi2DoStep(c, 0.0, 1e-3, 1))?;
                call!(&log, None, f.fmi2GetFMUstate(c, &mut s))?;
                call!(&log, None, f.fmi2SerializedFMUstateSize(c, s, &mut size))?;
                let mut bytes = vec![0u8; size];
                let b = bytes.as_mut_ptr() as *mut c_char;
                call!(&log, None, f.fmi2SerializeFMUstate(c, s, b, size))?;
                Ok((s, bytes))
            })();
            (f.fmi2FreeInstance)(c);
            result
        }
    }
}
