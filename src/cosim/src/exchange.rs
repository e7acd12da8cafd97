//! What the closed loop through the packaged FMUs' C ABI needs of a host, so that it
//! is written once for both FMI versions (`closed_loop::gauss_seidel`): each host's
//! instance implements [`LoopInstance`] (the calls of a communication step), and
//! [`Exchanged`] holds the value references of the exchanged vectors, `J` per joint
//! vector (FMI 2.0: one per element, q[1]..q[3]; FMI 3.0: one per array).

use crate::Error;

/// One FMU instance as a closed loop drives it, through one of the hosts.
pub trait LoopInstance {
    /// The host's refusal of a call (an error status with what the FMU logged).
    type Error: std::fmt::Display + Into<Error>;
    fn get_reals(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), Self::Error>;
    fn set_reals(&mut self, vr: &[u32], values: &[f64]) -> Result<(), Self::Error>;
    fn get_booleans(&mut self, vr: &[u32], out: &mut [bool]) -> Result<(), Self::Error>;
    fn step(&mut self, t: f64, h: f64) -> Result<(), Self::Error>;
    /// Ends the run; what the FMU answers no longer matters.
    fn end(&mut self);
}

/// [`LoopInstance`] for a host's instance: its get and set of reals (`$get`,
/// `$set`), its `get_boolean`, `terminate` and the step `$step` (`|instance, t, h|`).
macro_rules! loop_instance {
    ($instance:ty, $error:ty, $get:ident, $set:ident, |$this:ident, $t:ident, $h:ident| $step:expr) => {
        impl LoopInstance for $instance {
            type Error = $error;
            #[inline]
            fn get_reals(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), Self::Error> {
                self.$get(vr, out)
            }
            #[inline]
            fn set_reals(&mut self, vr: &[u32], values: &[f64]) -> Result<(), Self::Error> {
                self.$set(vr, values)
            }
            #[inline]
            fn get_booleans(&mut self, vr: &[u32], out: &mut [bool]) -> Result<(), Self::Error> {
                self.get_boolean(vr, out)
            }
            #[inline]
            fn step(&mut self, $t: f64, $h: f64) -> Result<(), Self::Error> {
                let $this = self;
                $step
            }
            fn end(&mut self) {
                let _ = self.terminate();
            }
        }
    };
}

loop_instance!(
    fmi2_host::Instance<'_>,
    fmi2_host::CallError,
    get_real,
    set_real,
    |instance, t, h| instance.do_step(t, h)
);
// fmi3DoStep's out-arguments are not used by a fixed-step master.
loop_instance!(
    fmi3_host::Instance3<'_>,
    fmi3_host::CallError3,
    get_float64,
    set_float64,
    |instance, t, h| instance.do_step(t, h).map(|_| ()).map_err(|(e, _)| e)
);

/// The controller outputs a closed loop reads each step, in the order of `u` in
/// [`crate::closed_loop::Recorder::record`].
pub(crate) const CONTROLLER_OUTPUTS: [&str; 5] =
    ["tau", "error", "residual", "fault_estimate", "sliding"];

/// The value references a closed loop exchanges, `J` per joint vector.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Exchanged<const J: usize> {
    /// The plant's q, qd.
    pub plant_out: [[u32; J]; 2],
    pub plant_tau: [u32; J],
    /// The controller's q, qd.
    pub ctrl_in: [[u32; J]; 2],
    /// The controller's [`CONTROLLER_OUTPUTS`].
    pub ctrl_out: [[u32; J]; 5],
    pub detected: [u32; J],
}

impl<const J: usize> Exchanged<J> {
    /// The value references of the vectors of the interface page, `plant` and `ctrl`
    /// giving those of one vector of each FMU by its name.
    pub fn of(
        plant: impl Fn(&str) -> Result<[u32; J], Error>,
        ctrl: impl Fn(&str) -> Result<[u32; J], Error>,
    ) -> Result<Self, Error> {
        let plant_out = [plant("q")?, plant("qd")?];
        let plant_tau = plant("tau")?;
        let ctrl_in = [ctrl("q")?, ctrl("qd")?];
        let mut ctrl_out = [[0; J]; 5];
        for (vr, name) in ctrl_out.iter_mut().zip(CONTROLLER_OUTPUTS) {
            *vr = ctrl(name)?;
        }
        Ok(Exchanged {
            plant_out,
            plant_tau,
            ctrl_in,
            ctrl_out,
            detected: ctrl("fault_detected")?,
        })
    }
    #[inline]
    pub fn plant_out(&self) -> &[u32] {
        self.plant_out.as_flattened()
    }
    #[inline]
    pub fn ctrl_in(&self) -> &[u32] {
        self.ctrl_in.as_flattened()
    }
    #[inline]
    pub fn ctrl_out(&self) -> &[u32] {
        self.ctrl_out.as_flattened()
    }
}
