//! The FMI 3.0 FMU under test, and the legal Co-Simulation runs the tests compare (a
//! clean run before and after the adversarial sequences, runs in threads).

use crate::adversary::recorder::{record3, Recorder};
use crate::adversary::report::{run_ok, RunError, Status};
use crate::adversary::rules::{Foreign, StepRules};
use crate::adversary::Target;
use fmi2_export::{Causality, Start};
use fmi3_export::{Fmi3Description, Fmi3Type, Fmi3Variable};
use fmi3_host::RawFunctions;
use std::ffi::{c_void, CString};
use std::ptr::{null, null_mut};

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

/// Calls `f.name(args)` and turns a status other than OK into a [`RunError`]
/// naming the function (at time `at`) with the last message of `log`.
macro_rules! call {
    ($log:expr, $at:expr, $f:ident.$name:ident($($arg:expr),* $(,)?)) => {
        run_ok(Status::from_fmi3(($f.$name)($($arg),*)), "fmi3", stringify!($name), $at, $log)
    };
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

    fn vrs(&self, pick: impl Fn(&Fmi3Variable) -> bool) -> (Vec<u32>, usize) {
        let vars: Vec<&Fmi3Variable> = self
            .description
            .variables
            .iter()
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
    pub fn instantiate_cs(&self, name: &std::ffi::CStr, log: &Recorder) -> *mut c_void {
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

    fn instantiate(&self, name: &std::ffi::CStr, log: &Recorder) -> Result<*mut c_void, RunError> {
        let c = self.instantiate_cs(name, log);
        if c.is_null() {
            Err(RunError::Instantiate {
                function: "fmi3InstantiateCoSimulation",
            })
        } else {
            Ok(c)
        }
    }

    /// A short legal run on a new instance: start values, `steps` steps of 1 ms with
    /// [`Target::reference_input`] (element j of all Float64 inputs), all computed
    /// Float64 and Boolean values after each step, as bits.
    pub fn reference_run(&self, steps: usize) -> Result<Vec<u64>, RunError> {
        self.run(&[], steps)
    }

    /// A legal run with the Float64 parameters `params` (FMI 2.0 style names, see
    /// [`Target3::element`]) set before initialization.
    pub fn run(&self, params: &[(&str, f64)], steps: usize) -> Result<Vec<u64>, RunError> {
        let f = self.functions;
        let log = Box::new(Recorder::default());
        let c = self.instantiate(c"reference", &log)?;
        // SAFETY: FMI calls in the calling sequence on the live instance `c`.
        let result = (|| unsafe {
            for (name, x) in params {
                let (v, k) = self
                    .element(name)
                    .ok_or_else(|| RunError::NoVariable(name.to_string()))?;
                let mut values: Vec<f64> = self
                    .description
                    .starts(v)
                    .iter()
                    .map(|s| if let Start::Real(r) = s { *r } else { 0.0 })
                    .collect();
                values.resize(v.len(), 0.0);
                values[k - 1] = *x;
                let vr = v.value_reference;
                call!(
                    &log,
                    None,
                    f.fmi3SetFloat64(c, &vr, 1, values.as_ptr(), values.len())
                )?;
            }
            call!(
                &log,
                None,
                f.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
            )?;
            call!(&log, None, f.fmi3ExitInitializationMode(c))?;
            let out = self.drive_logged(c, 0.0, steps, &log)?;
            call!(&log, None, f.fmi3Terminate(c))?;
            Ok(out)
        })();
        // SAFETY: freed once.
        unsafe { (f.fmi3FreeInstance)(c) };
        result
    }

    /// Steps Co-Simulation instance `c` (of this FMU, in Step Mode) `steps` times by
    /// 1 ms from `t0`; the values of [`Target3::reference_run`].
    ///
    /// # Safety
    /// `c` is a Co-Simulation instance of this FMU, not freed.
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
        let d = &self.description;
        let (inputs, n_in) =
            self.vrs(|v| v.ty == Fmi3Type::Float64 && d.source(v).causality == Causality::Input);
        let (reals, n_reals) = self.vrs(|v| v.computed && v.ty == Fmi3Type::Float64);
        let (bools, n_bools) = self.vrs(|v| v.computed && v.ty == Fmi3Type::Boolean);
        let h = 1e-3;
        let mut out = Vec::with_capacity(steps * (n_reals + n_bools));
        let mut y = vec![0.0; n_reals];
        let mut b = vec![0u8; n_bools];
        let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
        for k in 0..steps {
            let t = t0 + k as f64 * h;
            let u: Vec<f64> = (0..n_in).map(|j| Target::reference_input(j, t)).collect();
            let at = Some(t);
            call!(
                log,
                at,
                f.fmi3SetFloat64(c, inputs.as_ptr(), inputs.len(), u.as_ptr(), n_in)
            )?;
            let flags = (&mut event, &mut terminate, &mut early, &mut last);
            call!(
                log,
                at,
                f.fmi3DoStep(c, t, h, true, flags.0, flags.1, flags.2, flags.3)
            )?;
            call!(
                log,
                at,
                f.fmi3GetFloat64(c, reals.as_ptr(), reals.len(), y.as_mut_ptr(), n_reals)
            )?;
            call!(
                log,
                at,
                f.fmi3GetBoolean(c, bools.as_ptr(), bools.len(), b.as_mut_ptr(), n_bools)
            )?;
            out.extend(y.iter().map(|x| x.to_bits()));
            out.extend(b.iter().map(|x| *x as u64));
        }
        Ok(out)
    }

    /// A state of this FMU taken after a step, and its serialized bytes (to give
    /// another FMU's driver as foreign). The state stays allocated.
    pub fn sample_state(&self) -> Result<(*mut c_void, Vec<u8>), RunError> {
        let f = self.functions;
        let log = Recorder::default();
        let c = self.instantiate(c"sample", &log)?;
        // SAFETY: FMI calls in the calling sequence on the live instance `c`.
        let result = (|| unsafe {
            let mut s = null_mut();
            let mut size = 0usize;
            call!(
                &log,
                None,
                f.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0)
            )?;
            call!(&log, None, f.fmi3ExitInitializationMode(c))?;
            self.drive_logged(c, 0.0, 1, &log)?;
            call!(&log, None, f.fmi3GetFMUState(c, &mut s))?;
            call!(&log, None, f.fmi3SerializedFMUStateSize(c, s, &mut size))?;
            let mut bytes = vec![0u8; size];
            call!(
                &log,
                None,
                f.fmi3SerializeFMUState(c, s, bytes.as_mut_ptr(), size)
            )?;
            Ok((s, bytes))
        })();
        // SAFETY: freed once (the state outlives it: states belong to the FMU).
        unsafe { (f.fmi3FreeInstance)(c) };
        result
    }
}
