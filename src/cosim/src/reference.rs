//! Reference trajectories of the plant computed with the physics crate directly
//! (`puma560::Plant::step`, no FMI in between), for comparing what importers get
//! out of Puma560.fmu with what the model itself computes.
//!
//! The experiment is the one a Co-Simulation master runs: communication points
//! `t_k = start + k h` (computed by multiplication, as fmpy does, never by
//! accumulation), the torque input evaluated at `t_k` and held over
//! `[t_k, t_k+1]`, and each step of size `t_k+1 - t_k` (what fmpy passes as
//! `communicationStepSize`) split into `ceil(h / max_step)` RK4 substeps inside
//! [`puma560::Plant::step`], as `fmi2DoStep` does.
//!
//! `cargo run --release -p cosim --bin reference-plant -- <out.csv> [--signal sine|step]
//! [--stop <s>] [--step <s>]` writes one row per communication point (t = 0 included):
//! `time,q1,q2,q3,qd1,qd2,qd3`, every number in Rust's shortest round-trip form.

use crate::Error;
use puma560::{FaultScenario, Plant, State, Vec3};
use std::io::Write;
use std::path::Path;

/// The torque input `tau(t)` in N.m, evaluated at the communication points.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// `tau(t) = [20 sin(2t), 30 + 10 cos(3t), 5 sin(t)]`.
    Sine,
    /// `tau = [10, 40, -5]` for `t < 1 s`, `[-10, 25, 5]` from `t = 1 s` (a step
    /// change at a communication point of any step size that divides 1 s).
    Step,
}

/// Time of the change of [`Signal::Step`], s.
pub const STEP_TIME: f64 = 1.0;
/// [`Signal::Step`] before and after [`STEP_TIME`], N.m.
pub const STEP_BEFORE: [f64; 3] = [10.0, 40.0, -5.0];
pub const STEP_AFTER: [f64; 3] = [-10.0, 25.0, 5.0];

impl Signal {
    pub fn parse(name: &str) -> Result<Signal, Error> {
        match name {
            "sine" => Ok(Signal::Sine),
            "step" => Ok(Signal::Step),
            _ => Err(Error::Experiment(format!(
                "unknown signal '{name}' (sine or step)"
            ))),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Signal::Sine => "sine",
            Signal::Step => "step",
        }
    }

    /// The torque command at time `t`.
    pub fn tau(self, t: f64) -> [f64; 3] {
        match self {
            Signal::Sine => [
                20.0 * (2.0 * t).sin(),
                30.0 + 10.0 * (3.0 * t).cos(),
                5.0 * t.sin(),
            ],
            Signal::Step => {
                if t < STEP_TIME {
                    STEP_BEFORE
                } else {
                    STEP_AFTER
                }
            }
        }
    }
}

/// One reference experiment. [`Experiment::default`] is the documented one: sine
/// input, uncertainty on, fault scenario paper1, 12 s in steps of 1 ms, max_step
/// 1 ms (the FMU's start value), q0 = qd0 = 0.
#[derive(Clone, Debug)]
pub struct Experiment {
    pub signal: Signal,
    pub start: f64,
    pub stop: f64,
    /// Communication step size h.
    pub step: f64,
    /// The FMU's `max_step` parameter.
    pub max_step: f64,
    pub uncertainty: bool,
    pub faults: FaultScenario,
    pub q0: [f64; 3],
    pub qd0: [f64; 3],
}

impl Default for Experiment {
    fn default() -> Self {
        Experiment {
            signal: Signal::Sine,
            start: 0.0,
            stop: 12.0,
            step: 1e-3,
            max_step: 1e-3,
            uncertainty: true,
            faults: FaultScenario::Paper1,
            q0: [0.0; 3],
            qd0: [0.0; 3],
        }
    }
}

/// The plant's state at one communication point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    pub time: f64,
    pub q: [f64; 3],
    pub qd: [f64; 3],
}

impl Experiment {
    /// Number of communication steps: `round((stop - start) / step)`.
    pub fn steps(&self) -> usize {
        ((self.stop - self.start) / self.step).round().max(0.0) as usize
    }

    /// The communication point `t_k = start + k h`.
    pub fn time(&self, k: usize) -> f64 {
        self.start + k as f64 * self.step
    }

    /// Runs the experiment; one row per communication point, `t_0` included.
    pub fn run(&self) -> Result<Vec<Row>, Error> {
        if !(self.step > 0.0 && self.max_step > 0.0 && self.stop >= self.start) {
            return Err(Error::Experiment(format!(
                "invalid experiment: step {} and max_step {} must be > 0, stop {} >= start {}",
                self.step, self.max_step, self.stop, self.start
            )));
        }
        let plant = Plant::new(self.uncertainty, self.faults);
        let mut state = State::new(Vec3::from(self.q0), Vec3::from(self.qd0));
        let row = |time: f64, s: &State| Row {
            time,
            q: [s.q[0], s.q[1], s.q[2]],
            qd: [s.qd[0], s.qd[1], s.qd[2]],
        };
        let n = self.steps();
        let mut rows = Vec::with_capacity(n + 1);
        rows.push(row(self.start, &state));
        for k in 0..n {
            let (t, next) = (self.time(k), self.time(k + 1));
            let tau = Vec3::from(self.signal.tau(t));
            state = plant
                .step(t, &state, &tau, next - t, self.max_step)
                .map_err(|e| Error::Model(e.to_string()))?;
            rows.push(row(next, &state));
        }
        Ok(rows)
    }
}

/// The CSV text of `rows`: header `time,q1,q2,q3,qd1,qd2,qd3`.
pub fn csv(rows: &[Row]) -> String {
    let mut out = String::from("time,q1,q2,q3,qd1,qd2,qd3\n");
    for r in rows {
        let fields: Vec<String> = std::iter::once(r.time)
            .chain(r.q)
            .chain(r.qd)
            .map(|x| format!("{x:?}"))
            .collect();
        out.push_str(&fields.join(","));
        out.push('\n');
    }
    out
}

pub fn write_csv(rows: &[Row], path: &Path) -> Result<(), Error> {
    let mut file = std::fs::File::create(path).map_err(Error::io(path))?;
    file.write_all(csv(rows).as_bytes())
        .map_err(Error::io(path))
}

/// Runs `experiment` and writes its trajectory to `out` (the `reference-plant`
/// binary); returns a line saying what was written.
pub fn write_reference(experiment: &Experiment, out: &Path) -> Result<String, Error> {
    let rows = experiment.run()?;
    write_csv(&rows, out)?;
    Ok(format!(
        "wrote {}: {} rows, signal {}, h = {} s, stop {} s",
        out.display(),
        rows.len(),
        experiment.signal.name(),
        experiment.step,
        experiment.stop
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_experiment_is_the_documented_one() {
        let e = Experiment::default();
        assert_eq!(e.steps(), 12_000);
        assert_eq!(e.time(12_000), 12.0);
        assert_eq!(e.signal.tau(0.0), [0.0, 40.0, 0.0]);
        assert_eq!(Signal::Step.tau(0.999), STEP_BEFORE);
        assert_eq!(Signal::Step.tau(1.0), STEP_AFTER);
    }

    #[test]
    fn csv_round_trips_the_numbers() {
        let e = Experiment {
            stop: 0.01,
            ..Experiment::default()
        };
        let rows = e.run().unwrap();
        assert_eq!(rows.len(), 11);
        let text = csv(&rows);
        let last = text.lines().last().unwrap();
        let parsed: Vec<f64> = last.split(',').map(|x| x.parse().unwrap()).collect();
        let r = rows.last().unwrap();
        assert_eq!(parsed[0], r.time);
        assert_eq!(&parsed[1..4], &r.q);
        assert_eq!(&parsed[4..7], &r.qd);
    }
}
