//! The matrix: the host conditions the fault diagnosis must hold in (step sizes,
//! variable steps, a Jacobi master, a quantized encoder) and the fault cases run in
//! each.

use crate::Error;
use cosim::closed_loop::{run_fmus, run_fmus_jacobi, JacobiMaster, Scenario, Trace};
use fmi2_host::Fmu;

/// A 16-bit encoder: 2π / 2^16 rad.
pub const ENCODER_16_BIT: f64 = std::f64::consts::TAU / 65536.0;

/// How a host runs the closed loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Condition {
    pub name: &'static str,
    /// Fixed step (s) when `pattern` is empty.
    pub step: f64,
    /// Steps in turn (s), or empty.
    pub pattern: &'static [f64],
    /// A Jacobi master (both FMUs stepped on the previous outputs) instead of the
    /// interface page's Gauss-Seidel order.
    pub jacobi: bool,
    /// The plant's `encoder_resolution` and the controller's `q_resolution` (rad), 0 = ideal.
    pub encoder: f64,
}

const fn fixed(name: &'static str, step: f64) -> Condition {
    Condition {
        name,
        step,
        pattern: &[],
        jacobi: false,
        encoder: 0.0,
    }
}

/// The conditions of the matrix.
pub const CONDITIONS: [Condition; 8] = [
    fixed("h = 0.5 ms", 5e-4),
    fixed("h = 1 ms", 1e-3),
    fixed("h = 2 ms", 2e-3),
    fixed("h = 5 ms", 5e-3),
    Condition {
        pattern: &[1.0e-3, 1.1e-3],
        ..fixed("steps 1.0 / 1.1 ms", 1e-3)
    },
    Condition {
        pattern: &[1e-3, 3e-3],
        ..fixed("steps 1 / 3 ms", 1e-3)
    },
    Condition {
        jacobi: true,
        ..fixed("Jacobi, h = 1 ms", 1e-3)
    },
    Condition {
        encoder: ENCODER_16_BIT,
        ..fixed("16-bit encoder, h = 1 ms", 1e-3)
    },
];

impl Condition {
    /// The longest step of the condition.
    pub fn max_step(&self) -> f64 {
        self.pattern.iter().copied().fold(self.step, f64::max)
    }
    /// The detection delay allowed: 50 ms, 100 ms at steps of 5 ms.
    pub fn detection_window(&self) -> f64 {
        if self.max_step() >= 5e-3 {
            0.1
        } else {
            0.05
        }
    }
    /// The tracking RMSE bound of paper1 on the reference (rad, every link).
    pub fn rmse_bound(&self) -> f64 {
        if self.encoder > 0.0 {
            5e-4
        } else if self.max_step() >= 5e-3 {
            5e-3
        } else {
            1e-3
        }
    }
    /// `s` under this condition.
    pub fn apply(&self, s: Scenario) -> Scenario {
        let mut s = Scenario {
            step: self.step,
            ..s
        }
        .steps_of(self.pattern);
        if self.encoder > 0.0 {
            s = s
                .plant("encoder_resolution", self.encoder)
                .controller("q_resolution", self.encoder);
        }
        s
    }
    /// Runs `s` under this condition through the packaged FMUs; a run that stopped
    /// before its end is an error.
    pub fn run(&self, plant: &Fmu, ctrl: &Fmu, s: &Scenario) -> Result<Trace, Error> {
        let s = self.apply(s.clone());
        let t = if self.jacobi {
            run_fmus_jacobi(plant, ctrl, &s, JacobiMaster::PLAIN)?
        } else {
            run_fmus(plant, ctrl, &s)?
        };
        Error::unless_stopped(self.name, t)
    }
}

/// A fault of one actuator (the plant's `fault[i].*` parameters, abrupt).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fault {
    /// 0-based joint.
    pub joint: usize,
    /// `"bias"` (N.m) or `"gain"` (times the commanded torque).
    pub kind: &'static str,
    pub value: f64,
    /// Onset (s), chosen off every step grid of the matrix.
    pub time: f64,
}

impl Fault {
    pub fn label(&self) -> String {
        format!("{} {} on joint {}", self.kind, self.value, self.joint + 1)
    }
    /// The scenario: on the reference, this fault alone, until 1.5 s after the onset.
    pub fn scenario(&self) -> Scenario {
        let j = self.joint + 1;
        Scenario {
            stop_time: self.time + 1.5,
            ..Scenario::paper().on_reference()
        }
        .plant("fault_scenario", "custom")
        .plant(&format!("fault[{j}].kind"), self.kind)
        .plant(&format!("fault[{j}].time"), self.time)
        .plant(&format!("fault[{j}].value"), self.value)
    }
}

/// The custom faults of the matrix, at onsets that are multiples of no step of the
/// matrix: a bias on each joint, and gain faults where the joint carries the torque
/// that makes them a fault at all. A gain fault `g τ0` is a fraction of the command,
/// and once the TDE compensates it the residual is `g / (1 + g)` times the torque the
/// joint needs. On the paper's reference joint 2 carries gravity (τ2 between −41 and
/// −9 N.m, never near 0): a 50 % loss (about 10 to 40 N.m of residual) and a doubling
/// at 8.31 s, where τ2 is about −30 to −41 N.m for the 1.5 s of the run (15 to 20 N.m);
/// joint 3 carries 8.5 to 10.7 N.m from 1.5 to 6.2 s (of every 10 s): a 75 % loss at
/// 3.21 s (about 27 N.m). Joint 1 needs at most 3 N.m and its torque changes sign
/// every few seconds: any gain fault on it is a few N.m that crosses zero with τ1,
/// below the healthy residual, so no residual test can flag it and keep the flag up;
/// it is left out.
pub const CUSTOM_FAULTS: [Fault; 6] = [
    Fault {
        joint: 0,
        kind: "bias",
        value: -12.0,
        time: 3.14137,
    },
    Fault {
        joint: 1,
        kind: "bias",
        value: 20.0,
        time: 4.27183,
    },
    Fault {
        joint: 2,
        kind: "bias",
        value: 10.0,
        time: 5.52341,
    },
    Fault {
        joint: 1,
        kind: "gain",
        value: 1.0,
        time: 8.31173,
    },
    Fault {
        joint: 1,
        kind: "gain",
        value: -0.5,
        time: 6.11037,
    },
    Fault {
        joint: 2,
        kind: "gain",
        value: -0.75,
        time: 3.21337,
    },
];

/// The fault-free run from rest (the paper's start: q = qd = 0, the reference moving).
pub fn fault_free_from_rest() -> Scenario {
    Scenario::paper()
}

/// The fault-free run on the reference.
pub fn fault_free_on_reference() -> Scenario {
    Scenario::paper().on_reference()
}

/// Fault 1 of the paper on the reference.
pub fn paper1() -> Scenario {
    Scenario::paper()
        .plant("fault_scenario", "paper1")
        .on_reference()
}

/// The onset of fault 1 of the paper (s), from the plant's own fault scenario.
pub fn paper1_onset() -> f64 {
    puma560::FaultScenario::Paper1.onsets()[0].expect("paper1 faults actuator 1")
}

/// The start-up case: a 12 N.m bias on joint 1 from t = 0.1 s, from rest.
pub const STARTUP_FAULT_TIME: f64 = 0.1;
pub fn startup_bias() -> Scenario {
    Scenario {
        stop_time: 1.0,
        ..Scenario::paper()
    }
    .plant("fault_scenario", "custom")
    .plant("fault[1].kind", "bias")
    .plant("fault[1].time", STARTUP_FAULT_TIME)
    .plant("fault[1].value", 12.0)
}
