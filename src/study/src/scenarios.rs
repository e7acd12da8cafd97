//! The scenarios of section V: the paper's constants (fault onsets, the published
//! tables, the readings' bounds), the table rows, and the cases the study runs.

use crate::options::Options;
use cosim::closed_loop::Scenario;

/// Fault onsets of the paper's scenarios (s).
pub const FAULT_1_TIME: f64 = 10.0;
pub const FAULT_2_TIMES: [f64; 2] = [10.0, 20.0];

/// Bound of the convergence time (rad): the error has converged at the first time
/// after which |e_i| < this on every link (until the fault, or the end of the run).
pub const CONVERGENCE_BOUND: f64 = 1e-3;

/// A detection counts as timely when it comes within this long after the onset (s).
pub const DETECTION_WINDOW: f64 = 0.5;

/// The start-up from rest (s): the differentiator and the TDE settle from the
/// mismatch between the arm at rest and the moving reference; detection flags in
/// this window are reported apart from the isolation claims.
pub const STARTUP: f64 = 0.5;

/// The quantization step of the second BD / SOED pair of Fig. 7 (rad): an 18-bit
/// encoder, 2π / 2^18. The paper does not say what its measurements were; with an
/// ideal angle, backward differences are nearly exact at 1 ms.
pub const ENCODER_RESOLUTION: f64 = std::f64::consts::TAU / 262_144.0;

/// The initial angle of every joint in the second set of Fig. 11 (rad): the arm at
/// rest away from the reference, so that the surfaces' nonlinear terms matter (from
/// q = 0 only joint 2 has an error, of at most 0.02 rad, where NTSM and NFTSM differ
/// by sigma1 |e|^phi, which is negligible).
pub const OFFSET: f64 = 0.3;

/// The rows of Tables I and II: display name, `controller`, `reaching` (None: CTC).
pub const VARIANTS: [(&str, &str, Option<&str>); 7] = [
    ("CTC", "CTC", None),
    ("PFTC-Continuous", "PFTC", Some("continuous")),
    ("AFTC-Continuous", "AFTC", Some("continuous")),
    ("PFTC-Sigmoid", "PFTC", Some("sigmoid")),
    ("AFTC-Sigmoid", "AFTC", Some("sigmoid")),
    ("PFTC-STW", "PFTC", Some("superTwisting")),
    ("AFTC-STW", "AFTC", Some("superTwisting")),
];

/// The index of AFTC-STW, the default controller, in [`VARIANTS`].
pub const AFTC_STW: usize = 6;

/// The published RMSE values (rad) of Table I (fault δτ1), links 1..3, in the order
/// of [`VARIANTS`]: reference data of the paper.
pub const PAPER_TABLE_I: [[f64; 3]; 7] = [
    [0.1764, 0.0203, 0.0831],
    [0.0728, 0.0024, 0.0222],
    [5.8044e-4, 5.4804e-4, 5.7779e-4],
    [0.0016, 3.9113e-4, 6.3513e-4],
    [5.2023e-4, 5.1494e-4, 5.2716e-4],
    [0.0015, 3.3972e-4, 4.0745e-4],
    [4.3931e-4, 3.4311e-4, 4.0185e-4],
];

/// The published RMSE values (rad) of Table II (fault δτ2).
pub const PAPER_TABLE_II: [[f64; 3]; 7] = [
    [0.0191, 0.1204, 0.1650],
    [0.0021, 0.0423, 0.0788],
    [5.8002e-4, 5.4817e-4, 5.7931e-4],
    [6.2305e-4, 8.1293e-4, 0.3315],
    [5.2099e-4, 5.1482e-4, 4.7869e-4],
    [4.3993e-4, 8.9438e-4, 0.0020],
    [4.3930e-4, 3.4318e-4, 4.3169e-4],
];

/// The fault of a scenario.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    None,
    /// δτ1: 12 N.m bias on actuator 1 from 10 s.
    Paper1,
    /// δτ2: actuator 2 from 10 s, actuator 3 from 20 s (`paper2`, or `paper2Loss`).
    Paper2,
}

impl Fault {
    /// The plant's `fault_scenario` item.
    pub fn item(self, loss: bool) -> &'static str {
        match self {
            Fault::None => "none",
            Fault::Paper1 => "paper1",
            Fault::Paper2 if loss => "paper2Loss",
            Fault::Paper2 => "paper2",
        }
    }
    /// The onset of the fault on each actuator (None: that actuator stays healthy).
    pub fn onsets(self) -> [Option<f64>; 3] {
        match self {
            Fault::None => [None; 3],
            Fault::Paper1 => [Some(FAULT_1_TIME), None, None],
            Fault::Paper2 => [None, Some(FAULT_2_TIMES[0]), Some(FAULT_2_TIMES[1])],
        }
    }
    /// The first onset, if any.
    pub fn first_onset(self) -> Option<f64> {
        self.onsets().iter().flatten().copied().reduce(f64::min)
    }
    pub(crate) fn label(self) -> &'static str {
        match self {
            Fault::None => "fault-free",
            Fault::Paper1 => "δτ1",
            Fault::Paper2 => "δτ2",
        }
    }
}

/// What a case is for (a case may serve several figures; these are its main one).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// A row of Table I / II (or of the fault-free table); index into [`VARIANTS`].
    Table(usize),
    /// Fig. 7: the default controller with another `velocity_source`.
    Velocity,
    /// Fig. 11: the default controller with another `surface`.
    Surface,
}

/// One scenario of the study.
#[derive(Clone, Debug)]
pub struct Case {
    /// File-safe identifier, e.g. `AFTC-STW_paper1`.
    pub id: String,
    /// Human-readable name, e.g. `AFTC-STW, δτ1`.
    pub label: String,
    pub fault: Fault,
    pub purpose: Purpose,
    /// `surface` of the controller.
    pub surface: &'static str,
    /// `velocity_source` of the controller.
    pub velocity_source: &'static str,
    /// The plant's `encoder_resolution` when the case sets one (Fig. 7's quantized pair).
    pub encoder: Option<f64>,
    /// The initial angle of every joint when the case sets one (Fig. 11's offset start).
    pub q0: Option<f64>,
    pub scenario: Scenario,
}

/// The scenarios of section V, each once (a run that serves several figures is not
/// repeated): the seven controllers fault-free, under δτ1 and under δτ2 (Tables I,
/// II; Figs. 2-6, 8-10 use the AFTC-STW and other rows of these), the default
/// controller with backward differences under δτ1 (Fig. 7, against the SOED row), the
/// same pair with a quantized encoder ([`ENCODER_RESOLUTION`]), and the default
/// controller with NTSM and FTSM under δτ1 (Fig. 11, against the NFTSM row), and the
/// three surfaces again from rest at q0 = [`OFFSET`] on every joint.
pub fn cases(o: &Options) -> Vec<Case> {
    let stop_time = o.stop_time();
    let common = o.common_controller();
    let base = |fault: Fault| {
        let mut s = Scenario {
            stop_time,
            ..Scenario::paper()
        };
        s.plant.extend(o.plant.iter().cloned());
        s.controller.extend(common.iter().cloned());
        s.plant("fault_scenario", fault.item(o.loss))
    };
    let mut out = Vec::new();
    for fault in [Fault::None, Fault::Paper1, Fault::Paper2] {
        for (k, (name, controller, reaching)) in VARIANTS.iter().enumerate() {
            let mut s = base(fault)
                .controller("controller", controller)
                .controller("surface", "NFTSM")
                .controller("velocity_source", "SOED");
            if let Some(r) = reaching {
                s = s.controller("reaching", r);
            }
            out.push(Case {
                id: format!("{name}_{}", fault.item(o.loss)),
                label: format!("{name}, {}", fault.label()),
                fault,
                purpose: Purpose::Table(k),
                surface: "NFTSM",
                velocity_source: "SOED",
                encoder: None,
                q0: None,
                scenario: s,
            });
        }
    }
    let default = |s: Scenario| {
        s.controller("controller", "AFTC")
            .controller("reaching", "superTwisting")
    };
    out.push(Case {
        id: format!("AFTC-STW-BD_{}", Fault::Paper1.item(o.loss)),
        label: "AFTC-STW with backward differences, δτ1".into(),
        fault: Fault::Paper1,
        purpose: Purpose::Velocity,
        surface: "NFTSM",
        velocity_source: "backwardDifference",
        encoder: None,
        q0: None,
        scenario: default(base(Fault::Paper1))
            .controller("surface", "NFTSM")
            .controller("velocity_source", "backwardDifference"),
    });
    for (source, short) in [("backwardDifference", "BD"), ("SOED", "SOED")] {
        out.push(Case {
            id: format!("AFTC-STW-{short}-encoder_{}", Fault::Paper1.item(o.loss)),
            label: format!("AFTC-STW with {short} and an 18-bit encoder, δτ1"),
            fault: Fault::Paper1,
            purpose: Purpose::Velocity,
            surface: "NFTSM",
            velocity_source: source,
            encoder: Some(ENCODER_RESOLUTION),
            q0: None,
            scenario: default(base(Fault::Paper1))
                .plant("encoder_resolution", ENCODER_RESOLUTION)
                .controller("surface", "NFTSM")
                .controller("velocity_source", source),
        });
    }
    for (q0, surfaces) in [
        (None, &["NTSM", "FTSM"][..]),
        (Some(OFFSET), &["NTSM", "FTSM", "NFTSM"][..]),
    ] {
        for &surface in surfaces {
            let mut scenario = default(base(Fault::Paper1));
            let (id, label) = match q0 {
                None => (
                    format!("AFTC-STW-{surface}_{}", Fault::Paper1.item(o.loss)),
                    format!("AFTC-STW with {surface}, δτ1"),
                ),
                Some(x) => {
                    for j in 1..=3 {
                        scenario = scenario.plant(&format!("q0[{j}]"), x);
                    }
                    (
                        format!("AFTC-STW-{surface}-offset_{}", Fault::Paper1.item(o.loss)),
                        format!("AFTC-STW with {surface}, δτ1, from q0 = {x} rad"),
                    )
                }
            };
            out.push(Case {
                id,
                label,
                fault: Fault::Paper1,
                purpose: Purpose::Surface,
                surface,
                velocity_source: "SOED",
                encoder: None,
                q0,
                scenario: scenario
                    .controller("surface", surface)
                    .controller("velocity_source", "SOED"),
            });
        }
    }
    out
}
