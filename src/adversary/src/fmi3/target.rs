//! The FMI 3.0 FMU under test, and its calls of the legal Co-Simulation runs
//! (`../legal.rs`).

use super::Fmi3;
use crate::legal::{Call, Keep, LegalCalls, ReferenceIo};
use crate::recorder::{record3, Recorder};
use crate::report::{RunError, Status};
use crate::rules::{Foreign, StepRules};
use fmi2_export::{Causality, Start};
use fmi3_export::description::TIME_VALUE_REFERENCE;
use fmi3_export::{Fmi3Description, Fmi3Type, Fmi3Variable};
use fmi3_host::RawFunctions;
use std::ffi::{c_void, CStr, CString};
use std::ptr::null;

/// What the FMI 3.0 driver needs of one FMU.
pub struct Target3<'a> {
    pub functions: &'a RawFunctions,
    /// The model's FMI 3.0 variables (the source of its modelDescription.xml).
    pub description: Fmi3Description,
    pub token: String,
    pub resource_path: String,
    /// Another FMU's state, serialized state and instantiation token.
    pub foreign: Foreign,
    pub rules: StepRules,
}

impl<'a> Target3<'a> {
    /// The target for `functions` of the FMU described by `description`, with
    /// nothing foreign yet.
    pub fn new(
        functions: &'a RawFunctions,
        description: Fmi3Description,
        resource_path: String,
    ) -> Self {
        Target3 {
            functions,
            token: description.instantiation_token.clone(),
            rules: StepRules::of(description.definition().model_identifier),
            description,
            resource_path,
            foreign: Foreign::default(),
        }
    }

    /// The FMU declares Model Exchange.
    pub fn model_exchange(&self) -> bool {
        self.description.model_exchange.is_some()
    }

    /// The number of continuous states (Model Exchange).
    pub fn continuous_states(&self) -> usize {
        self.description
            .model_exchange
            .as_ref()
            .map_or(0, |me| me.state_elements.len())
    }

    /// The value references of the variables `pick` selects, and their number of
    /// values.
    fn select(&self, pick: impl Fn(&Fmi3Variable) -> bool) -> (Vec<u32>, usize) {
        let vars: Vec<&Fmi3Variable> = (self.description.variables.iter())
            .filter(|v| pick(v))
            .collect();
        (
            vars.iter().map(|v| v.value_reference).collect(),
            vars.iter().map(|v| v.len()).sum(),
        )
    }

    /// The variable and element (from 1) of an FMI 2.0 style name: `q0[2]` is element
    /// 2 of `q0`, `fault[1].kind` element 1 of `fault.kind`, a scalar its element 1.
    pub fn element(&self, name: &str) -> Option<(&Fmi3Variable, usize)> {
        let (array, k) = match (name.find('['), name.find(']')) {
            (Some(open), Some(close)) if open < close => (
                format!("{}{}", &name[..open], &name[close + 1..]),
                name[open + 1..close].parse().ok()?,
            ),
            _ => (name.to_string(), 1),
        };
        let v = self.description.by_name(&array)?;
        (1..=v.len()).contains(&k).then_some((v, k))
    }

    /// A new Co-Simulation instance with the FMU's own token, logging into `log`
    /// (which must outlive it); null if refused.
    pub fn instantiate_cs(&self, name: &CStr, log: &Recorder) -> *mut c_void {
        let token = CString::new(self.token.as_str()).expect("no NUL in tokens");
        // SAFETY: valid arguments; the recorder outlives the instance.
        unsafe {
            (self.functions.fmi3InstantiateCoSimulation)(
                name.as_ptr(),
                token.as_ptr(),
                null(),
                false,
                false,
                false,
                false,
                null(),
                0,
                log.environment(),
                Some(record3),
                null(),
            )
        }
    }
}

impl LegalCalls for Target3<'_> {
    type V = Fmi3;
    const INSTANTIATE: &'static str = "fmi3InstantiateCoSimulation";

    fn functions(&self) -> &RawFunctions {
        self.functions
    }

    fn new_instance(&self, name: &CStr, log: &Recorder) -> Result<(*mut c_void, Keep), RunError> {
        Ok((self.instantiate_cs(name, log), None))
    }

    fn reference_io(&self) -> ReferenceIo {
        let d = &self.description;
        let float64 = |v: &Fmi3Variable| v.ty == Fmi3Type::Float64;
        ReferenceIo {
            inputs: self.select(|v| float64(v) && d.source(v).causality == Causality::Input),
            reals: self.select(|v| v.computed && float64(v)),
            booleans: self.select(|v| v.computed && v.ty == Fmi3Type::Boolean),
        }
    }

    fn parameter(&self, name: &str, x: f64) -> Result<(u32, Vec<f64>), RunError> {
        let (v, k) = (self.element(name)).ok_or_else(|| RunError::NoVariable(name.to_string()))?;
        let mut values: Vec<f64> = (self.description.starts(v).iter())
            .map(|s| if let Start::Real(r) = s { *r } else { 0.0 })
            .collect();
        values.resize(v.len(), 0.0);
        values[k - 1] = x;
        Ok((v.value_reference, values))
    }

    unsafe fn set_reals(&self, c: *mut c_void, vrs: &[u32], values: &[f64]) -> Call {
        let (vr, n) = (vrs.as_ptr(), vrs.len());
        let st = (self.functions.fmi3SetFloat64)(c, vr, n, values.as_ptr(), values.len());
        (Status::from_fmi3(st), "fmi3SetFloat64")
    }

    unsafe fn get_reals(&self, c: *mut c_void, vrs: &[u32], values: &mut [f64]) -> Call {
        let (vr, n) = (vrs.as_ptr(), vrs.len());
        let st = (self.functions.fmi3GetFloat64)(c, vr, n, values.as_mut_ptr(), values.len());
        (Status::from_fmi3(st), "fmi3GetFloat64")
    }

    unsafe fn get_booleans(&self, c: *mut c_void, vrs: &[u32], values: &mut [u64]) -> Call {
        let mut b = vec![0u8; values.len()];
        let (vr, n) = (vrs.as_ptr(), vrs.len());
        let st = (self.functions.fmi3GetBoolean)(c, vr, n, b.as_mut_ptr(), b.len());
        for (x, b) in values.iter_mut().zip(b) {
            *x = b as u64;
        }
        (Status::from_fmi3(st), "fmi3GetBoolean")
    }

    unsafe fn enter_initialization(&self, c: *mut c_void) -> Call {
        let f = self.functions;
        let st = (f.fmi3EnterInitializationMode)(c, false, 0.0, 0.0, false, 0.0);
        (Status::from_fmi3(st), "fmi3EnterInitializationMode")
    }

    unsafe fn exit_initialization(&self, c: *mut c_void) -> Call {
        let st = (self.functions.fmi3ExitInitializationMode)(c);
        (Status::from_fmi3(st), "fmi3ExitInitializationMode")
    }

    unsafe fn do_step(&self, c: *mut c_void, t: f64, h: f64) -> Call {
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        let flags = (&mut event, &mut terminate, &mut early, &mut last);
        let st = (self.functions.fmi3DoStep)(c, t, h, true, flags.0, flags.1, flags.2, flags.3);
        (Status::from_fmi3(st), "fmi3DoStep")
    }

    unsafe fn terminate(&self, c: *mut c_void) -> Call {
        let st = (self.functions.fmi3Terminate)(c);
        (Status::from_fmi3(st), "fmi3Terminate")
    }

    unsafe fn time(&self, c: *mut c_void) -> Option<f64> {
        let mut t = 0.0;
        let st = (self.functions.fmi3GetFloat64)(c, &TIME_VALUE_REFERENCE, 1, &mut t, 1);
        (st == 0).then_some(t)
    }
}
