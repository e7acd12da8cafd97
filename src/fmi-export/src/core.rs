//! The version-neutral core of an instance, driven by the FMI 2.0 layer
//! (`fmi2-export`) and the FMI 3.0 layer (`fmi3-export`) alike: the variable
//! values, the model, the time, the stale output groups, tuning with its rollback, the
//! checks and bookkeeping of a step, and the payload of a serialized FMU state.
//!
//! What differs between the versions stays with each layer: the state machine (which
//! call is allowed when, and so which [`Compute`] a read gets), the C ABI, the names of
//! the calls in messages, and the value references (FMI 3.0 arrays map onto the FMI 2.0
//! scalars, whose [`Values`] this core holds).

use crate::description::Description;
use fmi_model::logger::Logger;
use fmi_model::state::{Reader, Writer};
use fmi_model::variables::{Values, VarType};
use fmi_model::{Failure, Model, ModelError};

/// What a read may compute, as the layer's state machine decides.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Compute {
    /// Initialization mode: the parameters may have changed since the last read, so
    /// the model is initialized again (idempotent) before groups are computed.
    Initialize,
    /// After initialization, and after a terminate that followed a successful step
    /// (the final values): stale groups are computed from the model as it stands.
    Current,
    /// Nothing is computed (a failed step, the error state): the last values stand.
    Nothing,
}

/// Values, model, time and output-group bookkeeping of one instance.
pub struct Core<M> {
    pub values: Values,
    pub model: M,
    pub time: f64,
    pub start_time: f64,
    pub stop_time: Option<f64>,
    /// One bit per output group whose outputs in `values` do not belong to the
    /// current inputs, parameters and time (see [`Model::calculate_outputs`]).
    pub stale: u64,
    /// Set when a step was discarded: the model cannot go on from this point.
    pub halted: bool,
    /// Every output group of the model (the description's).
    pub all_groups: u64,
}

impl<M: Clone> Clone for Core<M> {
    fn clone(&self) -> Self {
        Core {
            values: self.values.clone(),
            model: self.model.clone(),
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            stale: self.stale,
            halted: self.halted,
            all_groups: self.all_groups,
        }
    }
    /// Reuses the value vectors (restoring an FMU state allocates nothing for them).
    fn clone_from(&mut self, s: &Self) {
        self.values.clone_from(&s.values);
        self.model = s.model.clone();
        self.time = s.time;
        self.start_time = s.start_time;
        self.stop_time = s.stop_time;
        self.stale = s.stale;
        self.halted = s.halted;
        self.all_groups = s.all_groups;
    }
}

/// Why a step is refused before the model sees it (an error, with [`StepRefusal::message`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepRefusal {
    PointNotFinite,
    StepNotPositive,
    /// The communication point is not the FMU's time up to rounding ([`crate::time`]).
    PointMismatch {
        expected: f64,
        tolerance: f64,
    },
    /// `point + step` rounds to `point`, or advances less than [`Model::MIN_STEP`].
    TooShort {
        min_step: f64,
    },
    PastStop {
        stop: f64,
    },
}

impl StepRefusal {
    /// The message naming what was wrong (without the function's name).
    #[cold]
    #[inline(never)]
    pub fn message(&self, point: f64, step: f64) -> String {
        let end = point + step;
        match *self {
            StepRefusal::PointNotFinite => {
                format!("currentCommunicationPoint {point} is not finite")
            }
            StepRefusal::StepNotPositive => {
                format!("communicationStepSize {step} is not a positive finite number")
            }
            StepRefusal::PointMismatch {
                expected,
                tolerance,
            } => format!(
                "currentCommunicationPoint {point} does not match the FMU's time: expected \
                 {expected} (the end of the last step, or the start time), given {point}, \
                 {:e} s off; rounding of the master's time accounts for at most {tolerance:e} s",
                point - expected
            ),
            StepRefusal::TooShort { .. } if end == point => format!(
                "communicationStepSize {step} does not advance the time: {point} + {step} \
                 rounds to {point} in double precision"
            ),
            StepRefusal::TooShort { min_step } => format!(
                "communicationStepSize {step} at {point} advances the time by {:e} s, \
                 less than this model's smallest step {min_step:e} s",
                end - point
            ),
            StepRefusal::PastStop { stop } => {
                format!("the step to {end} goes past stopTime {stop}")
            }
        }
    }
}

/// How a step failed: refused before the model saw it, or by the model (a discard
/// also sets [`Core::halted`]).
#[derive(Clone, Debug, PartialEq)]
pub enum StepFailure {
    Refused(StepRefusal),
    Model(ModelError),
}

impl<M: Model> Core<M> {
    pub fn new(d: &Description) -> Self {
        Core {
            values: d.start_values.clone(),
            model: M::new(),
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            stale: d.all_groups,
            halted: false,
            all_groups: d.all_groups,
        }
    }

    /// Back to the state after instantiation.
    pub fn reset(&mut self, d: &Description) {
        *self = Core::new(d);
    }

    /// Checks the experiment's times (tolerance, start, stop) and sets them; the
    /// message names what was wrong.
    pub fn setup(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<(), String> {
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return Err(format!("tolerance {tol} is not a positive finite number"));
            }
        }
        if !start_time.is_finite() {
            return Err(format!("startTime {start_time} is not finite"));
        }
        if let Some(stop) = stop_time {
            if !(stop.is_finite() && stop >= start_time) {
                return Err(format!(
                    "stopTime {stop} is not a finite time at or after startTime {start_time}"
                ));
            }
        }
        self.start_time = start_time;
        self.time = start_time;
        self.stop_time = stop_time;
        self.stale = self.all_groups;
        Ok(())
    }

    /// Initializes the model from the values (leaving initialization mode). What the
    /// outputs computed during initialization prepared is gone: every group is stale.
    pub fn initialize(&mut self, log: &Logger) -> Result<(), ModelError> {
        self.model.initialize(self.start_time, &self.values, log)?;
        self.stale = self.all_groups;
        Ok(())
    }

    /// Brings the output groups in `needs` up to date with the inputs, parameters and
    /// time, as `compute` allows; elsewhere the last values stand. A group that cannot
    /// be computed stays stale and its refusal is returned; nothing else changes (the
    /// model's state is intact: other inputs may be set, other groups read; a step that
    /// needs the group fails on its own).
    #[inline]
    pub fn refresh(
        &mut self,
        needs: u64,
        compute: Compute,
        log: &Logger,
    ) -> Result<(), ModelError> {
        let todo = needs & self.stale;
        if todo == 0 || compute == Compute::Nothing {
            return Ok(());
        }
        self.compute(todo, compute, log)
    }

    /// Inlined into the one out-of-line caller of a read, [`crate::session::Session`]'s
    /// refresh of stale groups (a call less per read of computed values).
    #[inline]
    fn compute(&mut self, mut todo: u64, compute: Compute, log: &Logger) -> Result<(), ModelError> {
        if compute == Compute::Initialize {
            self.model.initialize(self.start_time, &self.values, log)?;
        }
        while todo != 0 {
            let group = todo.trailing_zeros() as usize;
            self.model
                .calculate_outputs(group, self.time, &mut self.values, log)?;
            let bit = 1u64 << group;
            self.stale &= !bit;
            todo &= !bit;
        }
        Ok(())
    }

    /// Stores checked values (`writes`: index into the store, value) and marks the
    /// groups in `invalidates` stale. With `tunes` (a tunable parameter set after
    /// initialization) the model is handed the new values through [`Model::tune`]
    /// first; when it refuses them the old values are put back and nothing changed.
    #[inline]
    pub fn commit<T: Copy>(
        &mut self,
        tunes: bool,
        invalidates: u64,
        writes: impl Iterator<Item = (usize, T)> + Clone,
        slot: impl Fn(&mut Values) -> &mut Vec<T>,
        log: &Logger,
    ) -> Result<(), ModelError> {
        // Only a tuning keeps the old values (no allocation for the inputs of a step).
        let old: Vec<(usize, T)> = if tunes {
            writes
                .clone()
                .map(|(i, _)| (i, slot(&mut self.values)[i]))
                .collect()
        } else {
            Vec::new()
        };
        for (i, x) in writes {
            slot(&mut self.values)[i] = x;
        }
        if tunes {
            if let Err(e) = self.model.tune(self.time, &self.values, log) {
                // In reverse, so that an element given twice gets its first old value.
                for &(i, x) in old.iter().rev() {
                    slot(&mut self.values)[i] = x;
                }
                return Err(e);
            }
        }
        self.stale |= invalidates;
        Ok(())
    }

    /// Checks a step's arguments against the FMU's time, [`Model::MIN_STEP`] and the
    /// stop time. The point must be the FMU's time up to what the master's own time
    /// arithmetic can produce ([`crate::time`]); the FMU then adopts the master's point.
    #[inline]
    pub fn check_step(&self, point: f64, step: f64) -> Result<(), StepRefusal> {
        if !point.is_finite() {
            return Err(StepRefusal::PointNotFinite);
        }
        // Positive and finite in two comparisons (NaN fails the first).
        if !(step > 0.0 && step <= f64::MAX) {
            return Err(StepRefusal::StepNotPositive);
        }
        // The point a master normally passes is the FMU's time itself: no tolerance
        // to compute (it is never negative, so that point is always accepted).
        if point != self.time {
            let tolerance = crate::time::point_tolerance(self.time, point, self.start_time, step);
            if (point - self.time).abs() > tolerance {
                return Err(StepRefusal::PointMismatch {
                    expected: self.time,
                    tolerance,
                });
            }
        }
        let end = point + step;
        if end == point || end - point < M::MIN_STEP {
            return Err(StepRefusal::TooShort {
                min_step: M::MIN_STEP,
            });
        }
        if let Some(stop) = self.stop_time {
            if crate::time::ends_after(point, step, self.start_time, stop) {
                return Err(StepRefusal::PastStop { stop });
            }
        }
        Ok(())
    }

    /// A checked step: the outputs the model's step uses ([`Model::STEP_USES_OUTPUTS`]),
    /// then the model's step; on success the time is `point + step` and every group is
    /// stale. A discard (of the step or of the outputs it needs) halts the core.
    #[inline]
    pub fn step(&mut self, point: f64, step: f64, log: &Logger) -> Result<(), StepFailure> {
        self.check_step(point, step).map_err(StepFailure::Refused)?;
        // A step that reads only the state and the inputs needs no outputs: those of
        // the new inputs are computed when read (the values keep the last ones).
        let result = if M::STEP_USES_OUTPUTS {
            self.refresh(self.all_groups, Compute::Current, log)
        } else {
            Ok(())
        }
        .and_then(|()| self.model.do_step(point, step, &self.values, log));
        match result {
            Ok(()) => {
                self.time = point + step;
                self.stale = self.all_groups;
                Ok(())
            }
            Err(e) => {
                if e.failure == Failure::Discard {
                    self.halted = true;
                }
                Err(StepFailure::Model(e))
            }
        }
    }

    /// Appends the payload of a serialized state: times, stale groups, the halted
    /// flag, all values, and the model's own state (length-prefixed).
    pub fn write(&self, w: &mut Writer<'_>) {
        w.f64(self.time);
        w.f64(self.start_time);
        w.bool(self.stop_time.is_some());
        w.f64(self.stop_time.unwrap_or(0.0));
        w.u64(self.stale);
        w.bool(self.halted);
        w.u64(self.values.reals.len() as u64);
        w.f64s(&self.values.reals);
        w.u64(self.values.integers.len() as u64);
        for x in &self.values.integers {
            w.i32(*x);
        }
        w.u64(self.values.booleans.len() as u64);
        for x in &self.values.booleans {
            w.bool(*x);
        }
        let mut model = Vec::new();
        self.model.save_state(&mut model);
        w.bytes(&model);
    }

    /// Reads and checks what [`Core::write`] wrote, for the FMU of `d`: the counts of
    /// the values, every input and parameter as a set would check it (corrupted bytes
    /// are refused here and never reach the model), computed Reals finite, the model
    /// rebuilt from the parameters when `initialized`, then its own state loaded over
    /// it. `stores` names the three stores in messages (Reals, Integers, Booleans).
    pub fn read(
        r: &mut Reader<'_>,
        d: &Description,
        initialized: bool,
        stores: [&str; 3],
    ) -> Result<Self, String> {
        let time = r.f64()?;
        let start_time = r.f64()?;
        let has_stop = r.bool()?;
        let stop = r.f64()?;
        let stale = r.u64()?;
        if stale & !d.all_groups != 0 {
            return Err(format!(
                "stale output groups {stale:#x}: this FMU has groups {:#x}",
                d.all_groups
            ));
        }
        let halted = r.bool()?;
        let start = &d.start_values;
        let mut values = start.clone();
        // Each store: its length as this FMU has it, then the values.
        let count = |r: &mut Reader<'_>, name: &str, n: usize| -> Result<(), String> {
            let given = r.u64()?;
            if given != n as u64 {
                return Err(format!("state has {given} {name}, this FMU {n}"));
            }
            Ok(())
        };
        count(r, stores[0], start.reals.len())?;
        r.f64_into(&mut values.reals)?;
        count(r, stores[1], start.integers.len())?;
        for x in values.integers.iter_mut() {
            *x = r.i32()?;
        }
        count(r, stores[2], start.booleans.len())?;
        for x in values.booleans.iter_mut() {
            *x = r.bool()?;
        }
        let model_bytes = r.bytes()?;
        r.finish()?;
        for v in &d.definition.variables {
            let vr = v.value_reference as usize;
            if v.is_computed() {
                // Computed values are restored as they were and, when the state says
                // their group is current, read back without computing: a state made by
                // a get of the FMU state never holds a non-finite one.
                if matches!(v.ty, VarType::Real { .. }) && !values.reals[vr].is_finite() {
                    return Err(format!(
                        "{} = {} is not a valid value",
                        v.name, values.reals[vr]
                    ));
                }
                continue;
            }
            match v.ty {
                VarType::Real { min, max, .. } => {
                    let x = values.reals[vr];
                    if !x.is_finite() || min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
                        return Err(format!("{} = {x} is not a valid value", v.name));
                    }
                }
                VarType::Enumeration(t) => {
                    let x = values.integers[vr];
                    if !d.enumeration(t).is_some_and(|e| e.contains(x)) {
                        return Err(format!("{} = {x} is not an item of {t}", v.name));
                    }
                }
                VarType::Integer | VarType::Boolean => {}
            }
        }
        // The model's configuration follows from the parameters, which are among the
        // values: rebuild it, then load the dynamic state over it.
        let mut model = M::new();
        if initialized {
            model
                .initialize(start_time, &values, &Logger::silent())
                .map_err(|e| format!("its parameters are refused: {}", e.message))?;
        }
        let mut mr = Reader::new(model_bytes);
        model.load_state(&mut mr)?;
        mr.finish()?;
        if !(time.is_finite() && start_time.is_finite() && (!has_stop || stop.is_finite())) {
            return Err("state holds a non-finite time".into());
        }
        Ok(Core {
            values,
            model,
            time,
            start_time,
            stop_time: has_stop.then_some(stop),
            stale,
            halted,
            all_groups: d.all_groups,
        })
    }
}
