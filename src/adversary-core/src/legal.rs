//! The legal Co-Simulation runs the tests compare, written once for both versions
//! over each version's calls ([`LegalCalls`]): a clean run before and after the
//! adversarial sequences, runs in threads, the sample state another FMU's driver is
//! given as foreign, and the instance the fuzzers and the drivers' clean-up make.

use super::recorder::Recorder;
use super::report::{run_ok, RunError, Status};
use super::session::Version;
use std::any::Any;
use std::ffi::{c_void, CStr};
use std::ptr::null_mut;

/// A status and the name of the function that returned it.
pub type Call = (Status, &'static str);

/// What an instance was given that must outlive it (FMI 2.0's callbacks).
pub type Keep = Option<Box<dyn Any>>;

/// The value references a reference run sets (every Real input) and reads (every
/// computed Real, then every computed Boolean), each with the number of values
/// they hold (FMI 3.0 arrays hold several).
pub struct ReferenceIo {
    pub inputs: (Vec<u32>, usize),
    pub reals: (Vec<u32>, usize),
    pub booleans: (Vec<u32>, usize),
}

/// One version's calls of a legal Co-Simulation run, and the runs made of them.
pub trait LegalCalls {
    type V: Version;
    /// The name of the Co-Simulation instantiation function.
    const INSTANTIATE: &'static str;

    fn functions(&self) -> &<Self::V as Version>::Functions;
    /// A new Co-Simulation instance named `name` with the FMU's own identity,
    /// logging into `log` (which must outlive it), and what else must outlive it;
    /// null if refused.
    fn new_instance(&self, name: &CStr, log: &Recorder) -> Result<(*mut c_void, Keep), RunError>;
    fn reference_io(&self) -> ReferenceIo;
    /// The value reference and all the values that give the Real parameter `name`
    /// (an FMI 2.0 name: an element of an FMI 3.0 array keeps the others' start
    /// values) the value `x`.
    fn parameter(&self, name: &str, x: f64) -> Result<(u32, Vec<f64>), RunError>;

    /// # Safety
    /// `c` is a live instance of this FMU; the slices hold the counts given.
    unsafe fn set_reals(&self, c: *mut c_void, vrs: &[u32], values: &[f64]) -> Call;
    /// # Safety
    /// As above.
    unsafe fn get_reals(&self, c: *mut c_void, vrs: &[u32], values: &mut [f64]) -> Call;
    /// # Safety
    /// As above; the Booleans read as 0 or 1 (whatever the FMU wrote, unchecked).
    unsafe fn get_booleans(&self, c: *mut c_void, vrs: &[u32], values: &mut [u64]) -> Call;
    /// The calls into initialization mode with no tolerance, start time 0 and no
    /// stop time (FMI 2.0: fmi2SetupExperiment first); the first that fails.
    ///
    /// # Safety
    /// `c` is a live instance of this FMU.
    unsafe fn enter_initialization(&self, c: *mut c_void) -> Call;
    /// # Safety
    /// As above.
    unsafe fn exit_initialization(&self, c: *mut c_void) -> Call;
    /// A step from `t` by `h`, no state kept from before (noSetFMUStatePriorToCurrentPoint).
    ///
    /// # Safety
    /// As above.
    unsafe fn do_step(&self, c: *mut c_void, t: f64, h: f64) -> Call;
    /// # Safety
    /// As above.
    unsafe fn terminate(&self, c: *mut c_void) -> Call;
    /// The time the instance is at, if it can say.
    ///
    /// # Safety
    /// As above.
    unsafe fn time(&self, c: *mut c_void) -> Option<f64>;

    /// The input every reference run gives Real input (element) `j` at time `t`.
    fn reference_input(j: usize, t: f64) -> f64 {
        (1.0 + j as f64) * (0.7 * t + j as f64).sin()
    }

    /// [`LegalCalls::new_instance`], a refusal as a [`RunError`].
    fn instantiate(&self, name: &CStr, log: &Recorder) -> Result<(*mut c_void, Keep), RunError> {
        let (c, keep) = self.new_instance(name, log)?;
        if c.is_null() {
            return Err(RunError::Instantiate {
                function: Self::INSTANTIATE,
            });
        }
        Ok((c, keep))
    }

    /// A short legal run on a new instance: start values, `steps` steps of 1 ms
    /// with [`LegalCalls::reference_input`], all computed Reals and Booleans after
    /// each step, as bits. Runs of the same binary must give the same bits.
    fn reference_run(&self, steps: usize) -> Result<Vec<u64>, RunError> {
        self.run(&[], steps)
    }

    /// A legal run on a new instance with the Real parameters `params` (FMI 2.0
    /// names) set before initialization; otherwise as [`LegalCalls::reference_run`].
    fn run(&self, params: &[(&str, f64)], steps: usize) -> Result<Vec<u64>, RunError> {
        let log = Box::new(Recorder::default());
        let (c, keep) = self.instantiate(c"reference", &log)?;
        // SAFETY: FMI calls in the calling sequence on the live instance `c`.
        let result = (|| unsafe {
            for (name, x) in params {
                let (vr, values) = self.parameter(name, *x)?;
                checked(&log, None, self.set_reals(c, &[vr], &values))?;
            }
            checked(&log, None, self.enter_initialization(c))?;
            checked(&log, None, self.exit_initialization(c))?;
            let out = self.drive_logged(c, 0.0, steps, &log)?;
            checked(&log, None, self.terminate(c))?;
            Ok(out)
        })();
        // SAFETY: freed once, before what it was given.
        unsafe { Self::V::free_instance(self.functions(), c) };
        drop(keep);
        result
    }

    /// Steps instance `c` (of this FMU, stepping) `steps` times by 1 ms from `t0`
    /// with [`LegalCalls::reference_input`]; the values of
    /// [`LegalCalls::reference_run`].
    ///
    /// # Safety
    /// `c` is a Co-Simulation instance of this FMU, not freed.
    unsafe fn drive(&self, c: *mut c_void, t0: f64, steps: usize) -> Result<Vec<u64>, RunError> {
        self.drive_logged(c, t0, steps, &Recorder::default())
    }

    /// [`LegalCalls::drive`], the last message of `log` in an error.
    ///
    /// # Safety
    /// As [`LegalCalls::drive`].
    unsafe fn drive_logged(
        &self,
        c: *mut c_void,
        t0: f64,
        steps: usize,
        log: &Recorder,
    ) -> Result<Vec<u64>, RunError> {
        let ReferenceIo {
            inputs: (inputs, n_in),
            reals: (reals, n_reals),
            booleans: (bools, n_bools),
        } = self.reference_io();
        let h = 1e-3;
        let mut out = Vec::with_capacity(steps * (n_reals + n_bools));
        let mut y = vec![0.0; n_reals];
        let mut b = vec![0u64; n_bools];
        for k in 0..steps {
            let t = t0 + k as f64 * h;
            let u: Vec<f64> = (0..n_in).map(|j| Self::reference_input(j, t)).collect();
            let at = Some(t);
            checked(log, at, self.set_reals(c, &inputs, &u))?;
            checked(log, at, self.do_step(c, t, h))?;
            checked(log, at, self.get_reals(c, &reals, &mut y))?;
            checked(log, at, self.get_booleans(c, &bools, &mut b))?;
            out.extend(y.iter().map(|x| x.to_bits()));
            out.extend_from_slice(&b);
        }
        Ok(out)
    }

    /// The computed Reals of instance `c` and the status of the get.
    ///
    /// # Safety
    /// `c` is a live instance of this FMU.
    unsafe fn outputs(&self, c: *mut c_void) -> (Status, Vec<f64>) {
        let (vrs, n) = self.reference_io().reals;
        let mut y = vec![0.0; n];
        (self.get_reals(c, &vrs, &mut y).0, y)
    }

    /// A state of this FMU taken after a step, and its serialized bytes (to give
    /// another FMU's driver as foreign). The state stays allocated.
    fn sample_state(&self) -> Result<(*mut c_void, Vec<u8>), RunError> {
        let f = self.functions();
        let log = Box::new(Recorder::default());
        let (c, keep) = self.instantiate(c"sample", &log)?;
        let [get, size_of, serialize, ..] = Self::V::FMU_STATE_FUNCTIONS.map(|i| Self::V::NAMES[i]);
        // SAFETY: FMI calls in the calling sequence on the live instance `c`.
        let result = (|| unsafe {
            let mut s = null_mut();
            let mut size = 0usize;
            checked(&log, None, self.enter_initialization(c))?;
            checked(&log, None, self.exit_initialization(c))?;
            self.drive_logged(c, 0.0, 1, &log)?;
            checked(&log, None, (Self::V::get_fmu_state(f, c, &mut s), get))?;
            let st = Self::V::serialized_size(f, c, s, &mut size);
            checked(&log, None, (st, size_of))?;
            let mut bytes = vec![0u8; size];
            let st = Self::V::serialize(f, c, s, bytes.as_mut_ptr(), size);
            checked(&log, None, (st, serialize))?;
            Ok((s, bytes))
        })();
        // SAFETY: freed once (the state outlives it: states belong to the FMU).
        unsafe { Self::V::free_instance(f, c) };
        drop(keep);
        result
    }
}

/// OK, or the [`RunError`] of the call (at time `at`) with the last message of `log`.
fn checked(log: &Recorder, at: Option<f64>, (status, function): Call) -> Result<(), RunError> {
    run_ok(status, &function[..4], function, at, log)
}
