//! The FMI 2.0 FMU under test, and its calls of the legal runs (`../legal.rs`).

use super::Fmi2;
use crate::legal::{Call, Keep, LegalCalls, ReferenceIo};
use crate::recorder::Recorder;
use crate::report::{RunError, Status};
use crate::rules::{Foreign, StepRules};
use fmi2_export::{Causality, Description, Store, Variable};
use fmi2_host::Functions;
use std::ffi::{c_int, c_void, CStr, CString};
use std::ptr::null;

/// fmi2StatusKind fmi2LastSuccessfulTime.
const LAST_SUCCESSFUL_TIME: c_int = 2;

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
    /// [`crate::fmi3::Target3::element`] takes too): different for every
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

    /// The value references of the variables `pick` selects.
    fn select(&self, pick: impl Fn(&Variable) -> bool) -> (Vec<u32>, usize) {
        let vrs: Vec<u32> = (self.description.definition.variables.iter())
            .filter(|v| pick(v))
            .map(|v| v.value_reference)
            .collect();
        let n = vrs.len();
        (vrs, n)
    }
}

impl LegalCalls for Target<'_> {
    type V = Fmi2;
    const INSTANTIATE: &'static str = "fmi2Instantiate";

    fn functions(&self) -> &Functions {
        self.functions
    }

    fn new_instance(&self, name: &CStr, log: &Recorder) -> Result<(*mut c_void, Keep), RunError> {
        let guid =
            CString::new(self.guid.as_str()).map_err(|_| RunError::Nul(self.guid.clone()))?;
        let callbacks = Box::new(log.callbacks());
        // SAFETY: valid arguments; the callbacks outlive the instance (returned).
        let c = unsafe {
            (self.functions.fmi2Instantiate)(
                name.as_ptr(),
                1,
                guid.as_ptr(),
                null(),
                &*callbacks,
                0,
                0,
            )
        };
        Ok((c, Some(callbacks)))
    }

    fn reference_io(&self) -> ReferenceIo {
        let real = |v: &Variable| v.ty.store() == Store::Real;
        ReferenceIo {
            inputs: self.select(|v| v.causality == Causality::Input && real(v)),
            reals: self.select(|v| v.is_computed() && real(v)),
            booleans: self.select(|v| v.is_computed() && v.ty.store() == Store::Boolean),
        }
    }

    fn parameter(&self, name: &str, x: f64) -> Result<(u32, Vec<f64>), RunError> {
        let v = (self.description.by_name(name))
            .ok_or_else(|| RunError::NoVariable(name.to_string()))?;
        Ok((v.value_reference, vec![x]))
    }

    unsafe fn set_reals(&self, c: *mut c_void, vrs: &[u32], values: &[f64]) -> Call {
        let st = (self.functions.fmi2SetReal)(c, vrs.as_ptr(), vrs.len(), values.as_ptr());
        (st.into(), "fmi2SetReal")
    }

    unsafe fn get_reals(&self, c: *mut c_void, vrs: &[u32], values: &mut [f64]) -> Call {
        let st = (self.functions.fmi2GetReal)(c, vrs.as_ptr(), vrs.len(), values.as_mut_ptr());
        (st.into(), "fmi2GetReal")
    }

    unsafe fn get_booleans(&self, c: *mut c_void, vrs: &[u32], values: &mut [u64]) -> Call {
        let mut b = vec![0 as c_int; vrs.len()];
        let st = (self.functions.fmi2GetBoolean)(c, vrs.as_ptr(), vrs.len(), b.as_mut_ptr());
        for (x, b) in values.iter_mut().zip(b) {
            *x = b as u64;
        }
        (st.into(), "fmi2GetBoolean")
    }

    unsafe fn enter_initialization(&self, c: *mut c_void) -> Call {
        let f = self.functions;
        let st = Status::from((f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0));
        if st != Status::Ok {
            return (st, "fmi2SetupExperiment");
        }
        (
            (f.fmi2EnterInitializationMode)(c).into(),
            "fmi2EnterInitializationMode",
        )
    }

    unsafe fn exit_initialization(&self, c: *mut c_void) -> Call {
        let st = (self.functions.fmi2ExitInitializationMode)(c);
        (st.into(), "fmi2ExitInitializationMode")
    }

    unsafe fn do_step(&self, c: *mut c_void, t: f64, h: f64) -> Call {
        ((self.functions.fmi2DoStep)(c, t, h, 1).into(), "fmi2DoStep")
    }

    unsafe fn terminate(&self, c: *mut c_void) -> Call {
        ((self.functions.fmi2Terminate)(c).into(), "fmi2Terminate")
    }

    unsafe fn time(&self, c: *mut c_void) -> Option<f64> {
        let mut t = 0.0;
        let st = (self.functions.fmi2GetRealStatus)(c, LAST_SUCCESSFUL_TIME, &mut t);
        (Status::from(st) == Status::Ok).then_some(t)
    }
}
