//! Aftc.fmu: the NFTSM controller family with TDE fault diagnosis, and the CTC and
//! PFTC baselines, one control update per communication step.
//!
//! [`variables`] declares the variables and enumerations, [`config`] maps the
//! parameters onto the control crate's configuration, `state` writes and reads the
//! controller's part of an FMU state.

mod config;
mod state;
pub mod variables;

pub use config::{configuration, controller};
pub use variables::{
    items, AftcVariables, DEFAULT_DETECTION_FILTER_TIME, DEFAULT_THRESHOLD,
    DEFAULT_THRESHOLD_WIDENING, DEFAULT_TORQUE_THRESHOLD, SOED_C, V,
};

use crate::{set_vec3, vec3};
use config::checked_controller;
use fmi_model::state::{Reader, Writer};
use fmi_model::{Logger, Model, ModelDefinition, ModelError, Values};
use ftc::{
    paper_reference, ControlError, ControlOutput, Controller, ControllerState, Measurement,
    Reference, Vec3,
};
use state::{read_sample, write_sample};

/// The nominal model: the plant's rigid-body model without uncertainty and faults,
/// from the physics crate itself.
fn nominal(q: &Vec3, qd: &Vec3) -> (ftc::Mat3, Vec3) {
    let rb = puma560::rigid_body(q, qd);
    (rb.m, rb.v + rb.g)
}

/// One control update: when, from which measurement (as set), the controller state it
/// leads to and its outputs.
#[derive(Clone, Copy, Debug)]
struct Sample {
    time: f64,
    measurement: Measurement,
    state: ControllerState,
    output: ControlOutput,
}

#[derive(Clone, Debug)]
pub struct AftcFmu {
    controller: Option<Controller>,
    external_reference: bool,
    omega: f64,
    predict_held_measurement: bool,
    /// The last committed sample, `None` before the first step; its time is the
    /// communication point of the step that committed it. Its flags log changes once;
    /// its diagnosis is what a read of a predicted sample reports.
    committed: Option<Sample>,
    /// The update of the current inputs, committed by the next step; its time is the
    /// FMU's time it was computed at (which may differ by a few ulps from the
    /// communication point the master passes to the step).
    pending: Sample,
    /// Whether `pending` was computed from a predicted position (the inputs held the
    /// last sample's); the step then recomputes it from the inputs as set.
    pending_predicted: bool,
}

const DOCUMENTATION: &str = include_str!("../aftc.html");

impl AftcFmu {
    /// One control update at `time` from the committed sample with measurement `meas`.
    fn update(
        &self,
        time: f64,
        values: &Values,
        meas: &Measurement,
    ) -> Result<(ControlOutput, ControllerState), ModelError> {
        let controller = self
            .controller
            .as_ref()
            .ok_or_else(|| ModelError::error("not initialized"))?;
        let reference = if self.external_reference {
            Reference {
                q: vec3(values, V.q_ref),
                qd: vec3(values, V.qd_ref),
                qdd: vec3(values, V.qdd_ref),
            }
        } else {
            paper_reference(self.omega, time)
        };
        let (state, dt) = match &self.committed {
            Some(c) => (c.state, time - c.time),
            None => (ControllerState::new(), 0.0),
        };
        controller
            .update(&nominal, &state, meas, &reference, dt)
            .map_err(|e| match e {
                ControlError::SurfaceSingular { joint } => ModelError::discard(format!(
                    "t = {time} s: the FTSM equivalent control is singular at joint {} (e = 0 with de/dt != 0); use NTSM or NFTSM",
                    joint + 1
                )),
                ControlError::NonFinite { what } => ModelError::discard(format!(
                    "t = {time} s: the control update produced a non-finite {what}; no torque is returned"
                )),
            })
    }
}

impl Model for AftcFmu {
    /// A control update divides by the time since the last sample, twice for an
    /// acceleration (backward differences, the TDE), and raises the results to the
    /// surface's powers: below a nanosecond (a 1 GHz sampling rate, far beyond any
    /// robot's) the rounding noise of the positions alone becomes accelerations of
    /// 1e2 rad/s2 and more, and at 1e-150 s and less the differences overflow, which
    /// would leave no output computable after an accepted step.
    const MIN_STEP: f64 = 1e-9;

    fn definition() -> ModelDefinition {
        let (variables, enumerations) = AftcVariables::declarations();
        crate::definition(
            "Aftc",
            "NFTSM fault tolerant controller with super-twisting reaching law and TDE fault diagnosis, with the CTC and PFTC baselines (Van, Ge, Ren)",
            (variables::with_parameter_dependencies(variables), enumerations),
            DOCUMENTATION,
        )
    }

    fn new() -> Self {
        AftcFmu {
            controller: None,
            external_reference: false,
            omega: std::f64::consts::PI / 5.0,
            predict_held_measurement: true,
            committed: None,
            pending: Sample {
                time: 0.0,
                measurement: Measurement {
                    q: Vec3::zeros(),
                    qd: Vec3::zeros(),
                },
                state: ControllerState::new(),
                output: ControlOutput::default(),
            },
            pending_predicted: false,
        }
    }

    fn initialize(&mut self, _start: f64, values: &Values, log: &Logger) -> Result<(), ModelError> {
        let controller = checked_controller(values, log)?;
        *self = AftcFmu::new();
        self.controller = Some(controller);
        self.external_reference = values.item(V.reference)? == items::Reference::External;
        self.omega = values.get(V.omega);
        self.predict_held_measurement = values.get(V.predict_held_measurement);
        if log.is_enabled(fmi_model::Category::Events) {
            log.event(&format!("initialized: {:?}", controller.config()));
        }
        Ok(())
    }

    /// Retuned gains and thresholds: the next control update (the one at the current
    /// communication point) uses them; the controller's state (differentiator, TDE
    /// memory, super-twisting integral, flags) carries on.
    fn tune(&mut self, time: f64, values: &Values, log: &Logger) -> Result<(), ModelError> {
        let controller = checked_controller(values, log)?;
        if log.is_enabled(fmi_model::Category::Events) {
            log.event(&format!("t = {time} s: tuned: {:?}", controller.config()));
        }
        self.controller = Some(controller);
        Ok(())
    }

    /// One group: a control update computes every output.
    fn calculate_outputs(
        &mut self,
        _group: usize,
        time: f64,
        values: &mut Values,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let measured = Measurement {
            q: vec3(values, V.q),
            qd: vec3(values, V.qd),
        };
        // A position identical to the last sample's carries no news: a moving arm's angle
        // changes every sample. A Jacobi master reads the command at t_k before it sets
        // q(t_k); computed from q(t_(k-1)) as is, the differentiator would see the arm
        // stop for a sample.
        let held = self.committed.as_ref().filter(|c| {
            self.predict_held_measurement && time > c.time && c.measurement.q == measured.q
        });
        let meas = match held {
            Some(c) => Measurement {
                q: c.state.predicted_position(&measured, time - c.time),
                qd: measured.qd,
            },
            None => measured,
        };
        let (output, state) = self.update(time, values, &meas)?;
        set_vec3(values, V.tau, &output.tau);
        // The command of a predicted sample bridges the missing measurement; the
        // diagnosis stays the one of the last measured sample, the differentiator's
        // prediction being no evidence of a fault.
        let diagnosis = held.map_or(&output, |c| &c.output);
        set_vec3(values, V.residual, &diagnosis.residual);
        set_vec3(values, V.fault_estimate, &diagnosis.fault_estimate);
        set_vec3(values, V.error, &diagnosis.error);
        set_vec3(values, V.sliding, &diagnosis.sliding);
        set_vec3(values, V.detection_threshold, &diagnosis.threshold);
        values.set(V.fault_detected, diagnosis.fault_detected);
        self.pending_predicted = held.is_some();
        self.pending = Sample {
            time,
            measurement: measured,
            state,
            output,
        };
        Ok(())
    }

    fn do_step(
        &mut self,
        time: f64,
        _step: f64,
        values: &Values,
        log: &Logger,
    ) -> Result<(), ModelError> {
        // The state advances on the measurement as set, never on a prediction: a master
        // that never sets q must not have the controller coast on its own estimate.
        if self.pending_predicted {
            let p = self.pending;
            let (output, state) = self.update(p.time, values, &p.measurement)?;
            self.pending = Sample { output, state, ..p };
            self.pending_predicted = false;
        }
        // The message is formatted only when the category is on: fmi2DoStep does not
        // allocate when a flag changes with logging off.
        let events = log.is_enabled(fmi_model::Category::Events);
        let before = self
            .committed
            .as_ref()
            .map_or([false; 3], |c| c.output.fault_detected);
        let now = self.pending.output.fault_detected;
        for (i, (now, before)) in now.into_iter().zip(before).enumerate() {
            if events && now != before {
                let what = if now {
                    "detected"
                } else {
                    "no longer detected"
                };
                log.event(&format!("t = {time} s: fault on actuator {} {what}", i + 1));
            }
        }
        self.committed = Some(Sample {
            time,
            ..self.pending
        });
        Ok(())
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        w.u8(state::LAYOUT);
        w.bool(self.committed.is_some());
        write_sample(&mut w, self.committed.as_ref().unwrap_or(&self.pending));
        write_sample(&mut w, &self.pending);
        w.bool(self.pending_predicted);
    }

    fn load_state(&mut self, input: &mut Reader<'_>) -> Result<(), String> {
        let layout = input.u8()?;
        if layout != state::LAYOUT {
            return Err(format!(
                "controller state layout {layout}, this FMU reads layout {}",
                state::LAYOUT
            ));
        }
        let has_committed = input.bool()?;
        let committed = read_sample(input)?;
        self.committed = has_committed.then_some(committed);
        self.pending = read_sample(input)?;
        self.pending_predicted = input.bool()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_export::Description;
    use ftc::{Law, ReachingLaw, Soed, Surface, VelocitySource};

    #[test]
    fn definition_is_valid_and_follows_the_interface() {
        crate::assert_declares(
            AftcFmu::definition(),
            &[
                "q[1]",
                "qd[3]",
                "q_ref[2]",
                "qd_ref[1]",
                "qdd_ref[3]",
                "tau[1]",
                "residual[2]",
                "fault_estimate[3]",
                "fault_detected[1]",
                "error[2]",
                "sliding[3]",
                "controller",
                "surface",
                "reaching",
                "velocity_source",
                "reference",
                "omega",
                "detection",
                "threshold[1]",
                "torque_threshold[3]",
                "sigma1",
                "K1",
                "lambda1",
                "filter_time",
                "Kp",
                "Kv",
                "eta",
                "epsilon_bar",
            ],
        );
    }

    #[test]
    fn default_soed_gains_are_levant_gains_for_the_documented_bound() {
        let s = Soed::levant(SOED_C);
        let start = Description::new(AftcFmu::definition())
            .unwrap()
            .start_values;
        assert!((start.get(V.lambda1) - s.lambda1).abs() < 0.05);
        assert!((start.get(V.lambda2) - s.lambda2).abs() < 0.05);
        assert!((start.get(V.lambda3) - s.lambda3).abs() < 1e-9);
    }

    #[test]
    fn a_controller_state_of_another_layout_is_refused() {
        let m = AftcFmu::new();
        let mut out = Vec::new();
        m.save_state(&mut out);
        let mut back = AftcFmu::new();
        assert_eq!(back.load_state(&mut Reader::new(&out)), Ok(()));
        out[0] = state::LAYOUT - 1;
        let e = back.load_state(&mut Reader::new(&out)).unwrap_err();
        assert!(e.contains(&format!("layout {}", state::LAYOUT - 1)), "{e}");
    }

    #[test]
    fn default_parameters_form_a_valid_configuration() {
        let d = Description::new(AftcFmu::definition()).unwrap();
        let c = configuration(&d.start_values).expect("defaults valid");
        assert_eq!(c.law, Law::Aftc);
        assert!(matches!(c.surface, Surface::Nftsm { .. }));
        assert!(matches!(c.reaching, ReachingLaw::SuperTwisting { .. }));
        assert!(matches!(c.velocity, VelocitySource::Soed(_)));
    }
}
