//! The detection tests (30) and their constants: which residual each test compares
//! with which thresholds (the residuals themselves are [`crate::motion_residual`],
//! [`crate::TorqueResidual`] and the TDE's `H̄`).

/// Fault detection (30): joint `i` is faulty when the residual exceeds its threshold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Detection {
    /// Thresholds (N m) on the motion residual [`crate::motion_residual`] low-passed with
    /// `filter_time` (the default test; FMU name `torque_threshold`): the torque the
    /// measured angles need minus the commands held over the last two intervals, with no
    /// differentiator, so the same thresholds hold at any step; widened after the start
    /// by `|M| b` for the differentiator's prior mismatch (see [`crate::PRIOR_GAIN`];
    /// nothing on a start on the reference).
    Torque([f64; 3]),
    /// Thresholds (rad/s²) on `|H̄|`, the residual as an acceleration, as in the paper's (30)
    /// (FMU name `threshold`).
    Acceleration([f64; 3]),
    /// Torque thresholds that widen where the TDE is known to be poor, on a residual
    /// filtered for the detection alone. `r` is the TDE residual `H` low-passed with
    /// `filter_time` here (the control keeps its own `H̄`); joint `i` is faulty when
    /// `|M(q) r|_i > torque_i + M_ii (b + widening · w_i)`, where
    /// - `b = (μ C τ² + μ C^(1/3) (δ/2)^(2/3)) / T_d` is Levant's accuracy of the
    ///   velocity estimate for samples `τ` apart and for angles quantized to
    ///   `δ` = `q_resolution` (the controller's configuration) (`C = λ3 / 1.1`,
    ///   μ = [`crate::SAMPLING_ACCURACY`], [`crate::NOISE_ACCURACY`]), as it shows in an
    ///   acceleration filtered over `T_d`;
    /// - `w` is held and decays with `T_d`: the largest change between samples of the
    ///   commanded acceleration without its TDE term (what the controller itself
    ///   commands), plus the differentiator's disagreement with the chord velocity of the
    ///   last interval beyond the quantum, over `T_d` (large while it converges, e.g. from a
    ///   wrong prior at a start from rest). The TDE term is left out so that a fault does
    ///   not widen its own threshold;
    /// - plus `|M| b` for the differentiator's prior mismatch after the start, as
    ///   [`Detection::Torque`].
    ///
    /// (FMU: `detection = adaptive`, `torque_threshold`, `threshold_widening`,
    /// `detection_filter_time`, `q_resolution`.)
    Adaptive {
        /// Fixed part (N m), as [`Detection::Torque`].
        torque: [f64; 3],
        /// The gain on the held command change and disagreement `w` (dimensionless, ≥ 0).
        widening: f64,
        /// Time constant (s, > 0) of the detection's own low-pass of the TDE residual
        /// (FMU `detection_filter_time`); at least one sampling interval.
        filter_time: f64,
    },
}

/// The constants μ of Levant's velocity accuracy bounds `|z1 − ẋ| ≤ μ C τ²` (samples τ
/// apart) and `≤ μ C^(1/3) ε^(2/3)` (samples known to ±ε), as used by
/// [`Detection::Adaptive`]; measured on the closed loop's fault-free runs
/// (fmu-build's condition matrix), with the margin of the fixed thresholds.
pub const SAMPLING_ACCURACY: f64 = 1.0;
/// See [`SAMPLING_ACCURACY`].
pub const NOISE_ACCURACY: f64 = 1.5;

/// How long, in residual filter times (`filter_time`, at least one sampling interval),
/// a raised flag's residual is averaged to decide whether it stays up. Why: above 1 ms
/// the closed loop chatters at a few samples' period (at 2 ms paper1's fault estimate
/// on joint 1 alternates between about 8 and 15 N.m around the 12 N.m bias, with a
/// threshold of 10 and a hold limit of 8 N.m), so a flag tested sample by sample drops
/// while the fault persists. The average over 5 filter times (50 ms by default) is the
/// fault's size with the chatter attenuated about 40 times at 2 ms; a fault that goes
/// away drops the flag within about one such time. Raising is unchanged (the filtered
/// residual against the threshold, sample by sample), so the delays are too.
pub const HOLD_FILTERS: f64 = 5.0;
