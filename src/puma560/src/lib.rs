//! Dynamics of the first three joints of the PUMA 560 (joints 4..6 locked at 0), after
//! Armstrong, Khatib & Burdick (1986), abbreviated model, with the uncertainties (49), (50)
//! and actuator faults (4), (5) of the simulation study that the FTC paper uses.
//!
//! The plant is
//!
//! ```text
//! M(q) q̈ + V(q, q̇) + G(q) + F(q, q̇) + τd(q̇) = τ0 + γ(t) δτ
//! ```
//!
//! Everything works on static 3-vectors and 3x3 matrices so that the right-hand side and the
//! RK4 step never allocate: they are the inner loop of a co-simulation unit.

// Physics only: nothing here needs unsafe code.
#![forbid(unsafe_code)]

use std::fmt;

/// Joint-space vector (joints 1..3).
pub type Vec3 = nalgebra::Vector3<f64>;
/// Joint-space 3x3 matrix.
pub type Mat3 = nalgebra::Matrix3<f64>;

/// Declares each `NAME = value` of a kind of the model's constants (`"what, unit": ...;`)
/// as a documented `pub const NAME: f64`: the values read as a table, as printed.
macro_rules! model_constants {
    ($($what:literal: $($name:ident = $value:literal),+;)+) => {
        $($(
            #[doc = concat!($what, ": `", stringify!($name), " = ", stringify!($value), "`.")]
            pub const $name: f64 = $value;
        )+)+
    };
}

/// Model constants of Armstrong, Khatib & Burdick (1986), abbreviated form.
pub mod constants {
    model_constants! {
        "Link inertial constant, kg m²":
            I1 = 1.43, I2 = 1.75, I3 = 1.38, I4 = 0.69, I5 = 0.372, I6 = 0.333, I7 = 0.298,
            I8 = -0.134, I9 = 0.0238, I10 = -0.0213, I11 = -0.0142, I12 = -0.011,
            I13 = -0.00379, I14 = 0.00164, I15 = 0.00125, I16 = 0.00124, I17 = 0.000642,
            I18 = 0.000431, I19 = 0.0003, I20 = -0.000202, I21 = -0.0001, I22 = -0.000058,
            I23 = 0.00004;
        "Motor (armature) inertia reflected to the joint, kg m²":
            IM1 = 1.14, IM2 = 4.71, IM3 = 0.827;
        "Gravity constant, N m": G1 = -37.2, G2 = -8.44, G3 = 1.02, G4 = 0.249, G5 = -0.0282;
    }

    /// Onset of the first fault of each paper scenario, s.
    pub const PAPER_FAULT_TIME_1: f64 = 10.0;
    /// Onset of the actuator-3 part of scenario δτ2, s.
    pub const PAPER_FAULT_TIME_2: f64 = 20.0;
    /// Bias of scenario δτ1 on actuator 1, N m.
    pub const PAPER1_BIAS: f64 = 12.0;
}

use constants::*;

/// Trigonometric functions of the configuration, computed once per evaluation.
#[derive(Clone, Copy, Debug)]
struct Trig {
    s2: f64,
    c2: f64,
    s3: f64,
    c3: f64,
    s23: f64,
    c23: f64,
    s223: f64,
    c223: f64,
}

impl Trig {
    #[inline]
    fn new(q: &Vec3) -> Self {
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        // sin/cos(2 q2 + q3) = sin/cos(q2 + (q2 + q3)): two products instead of a third sin_cos.
        let s223 = s2 * c23 + c2 * s23;
        let c223 = c2 * c23 - s2 * s23;
        Self {
            s2,
            c2,
            s3,
            c3,
            s23,
            c23,
            s223,
            c223,
        }
    }
}

#[inline]
fn mass_t(t: &Trig) -> Mat3 {
    let Trig {
        s2,
        c2,
        s3,
        c3,
        s23,
        c23,
        ..
    } = *t;
    let m11 = IM1
        + I1
        + I3 * c2 * c2
        + I7 * s23 * s23
        + I10 * s23 * c23
        + I11 * s2 * c2
        + I21 * s23 * s23
        + 2.0
            * (I5 * c2 * s23 + I12 * c2 * c23 + I15 * s23 * s23 + I16 * c2 * s23 + I22 * s23 * c23);
    let m12 = I4 * s2 + I8 * c23 + I9 * c2 + I13 * s23 - I18 * c23;
    let m13 = I8 * c23 + I13 * s23 - I18 * c23;
    let m22 = IM2 + I2 + I6 + 2.0 * (I5 * s3 + I12 * c3 + I15 + I16 * s3);
    let m23 = I5 * s3 + I6 + I12 * c3 + I16 * s3 + 2.0 * I15;
    let m33 = IM3 + I6 + 2.0 * I15;
    Mat3::new(m11, m12, m13, m12, m22, m23, m13, m23, m33)
}

#[inline]
fn velocity_t(t: &Trig, qd: &Vec3) -> Vec3 {
    let Trig {
        s2,
        c2,
        s3,
        c3,
        s23,
        c23,
        s223,
        c223,
    } = *t;
    let one_m_2s23 = 1.0 - 2.0 * s23 * s23;
    let s23c23 = s23 * c23;
    let b112 = 2.0
        * (-I3 * s2 * c2 + I5 * c223 + I7 * s23c23 - I12 * s223
            + 2.0 * I15 * s23c23
            + I16 * c223
            + I21 * s23c23
            + I22 * one_m_2s23)
        + I10 * one_m_2s23
        + I11 * (1.0 - 2.0 * s2 * s2);
    let b113 = 2.0
        * (I5 * c2 * c23 + I7 * s23c23 - I12 * c2 * s23
            + 2.0 * I15 * s23c23
            + I16 * c2 * c23
            + I21 * s23c23
            + I22 * one_m_2s23)
        + I10 * one_m_2s23;
    let b123 = 2.0 * (-I8 * s23 + I13 * c23 + I18 * s23);
    let b223 = 2.0 * (-I12 * s3 + I5 * c3 + I16 * c3);
    let c12 = I4 * c2 - I8 * s23 - I9 * s2 + I13 * c23 + I18 * s23;

    let (w1, w2, w3) = (qd[0] * qd[1], qd[0] * qd[2], qd[1] * qd[2]);
    let (u1, u2, u3) = (qd[0] * qd[0], qd[1] * qd[1], qd[2] * qd[2]);
    // V = B w + C u with the sparse B and C of equations.md written out.
    Vec3::new(
        b112 * w1 + b113 * w2 + b123 * w3 + c12 * u2 + 0.5 * b123 * u3,
        b223 * w3 - 0.5 * b112 * u1 + 0.5 * b223 * u3,
        -0.5 * b113 * u1 - 0.5 * b223 * u2,
    )
}

#[inline]
fn gravity_t(t: &Trig) -> Vec3 {
    let g3 = G2 * t.s23 + G4 * t.c23 + G5 * t.s23;
    Vec3::new(0.0, G1 * t.c2 + G3 * t.s2 + g3, g3)
}

#[inline]
fn friction_t(q1: f64, s2: f64, c2: f64, s3: f64, qd: &Vec3) -> Vec3 {
    Vec3::new(
        0.5 * qd[0] + (3.0 * q1).sin(),
        1.3 * qd[1] - 1.8 * (2.0 * s2 * c2),
        -1.8 * qd[2] - 2.0 * s3,
    )
}

/// Rigid-body terms at one state, sharing the trigonometry.
#[derive(Clone, Copy, Debug)]
pub struct RigidBody {
    /// Inertia matrix M(q), symmetric positive definite.
    pub m: Mat3,
    /// Coriolis and centrifugal torques V(q, q̇).
    pub v: Vec3,
    /// Gravity torques G(q).
    pub g: Vec3,
}

/// M, V and G at (q, q̇) with a single evaluation of the trigonometric functions
/// (the hot path: cheaper than calling the three functions separately).
#[inline]
pub fn rigid_body(q: &Vec3, qd: &Vec3) -> RigidBody {
    let t = Trig::new(q);
    RigidBody {
        m: mass_t(&t),
        v: velocity_t(&t, qd),
        g: gravity_t(&t),
    }
}

/// Inertia matrix M(q) (includes the armature inertias; depends on q2, q3 only).
#[inline]
pub fn mass_matrix(q: &Vec3) -> Mat3 {
    mass_t(&Trig::new(q))
}

/// Coriolis and centrifugal torques `V = B [q̇1q̇2, q̇1q̇3, q̇2q̇3] + C [q̇1², q̇2², q̇3²]`.
#[inline]
pub fn velocity_terms(q: &Vec3, qd: &Vec3) -> Vec3 {
    velocity_t(&Trig::new(q), qd)
}

/// Gravity torques G(q).
#[inline]
pub fn gravity(q: &Vec3) -> Vec3 {
    gravity_t(&Trig::new(q))
}

/// Potential energy P(q) with ∂P/∂q = G(q), zero-offset chosen as
/// `P = g1 s2 - g2 c23 - g3 c2 + g4 s23 - g5 c23`.
#[inline]
pub fn potential_energy(q: &Vec3) -> f64 {
    let (s2, c2) = q[1].sin_cos();
    let (s23, c23) = (q[1] + q[2]).sin_cos();
    G1 * s2 - G2 * c23 - G3 * c2 + G4 * s23 - G5 * c23
}

/// Kinetic energy ½ q̇ᵀ M(q) q̇.
#[inline]
pub fn kinetic_energy(q: &Vec3, qd: &Vec3) -> f64 {
    0.5 * qd.dot(&(mass_matrix(q) * qd))
}

/// Total mechanical energy K + P; conserved by the rigid-body model without inputs.
#[inline]
pub fn total_energy(q: &Vec3, qd: &Vec3) -> f64 {
    kinetic_energy(q, qd) + potential_energy(q)
}

/// Friction-like uncertainty F(q, q̇) of the simulation study, eq. (49):
/// `[0.5 q̇1 + sin 3q1, 1.3 q̇2 - 1.8 sin 2q2, -1.8 q̇3 - 2 sin q3]`.
///
/// As printed, the q̇3 coefficient is negative, so this term feeds energy into joint 3
/// (it is not dissipative); the sine terms are conservative (gradients of a potential).
#[inline]
pub fn friction(q: &Vec3, qd: &Vec3) -> Vec3 {
    let (s2, c2) = q[1].sin_cos();
    friction_t(q[0], s2, c2, q[2].sin(), qd)
}

/// Disturbance τd(q̇) of the simulation study, eq. (50): `[0.5 sin q̇1, 1.1 sin q̇2, 0.15 sin q̇3]`.
#[inline]
pub fn disturbance(qd: &Vec3) -> Vec3 {
    Vec3::new(0.5 * qd[0].sin(), 1.1 * qd[1].sin(), 0.15 * qd[2].sin())
}

/// Solve `M x = b` for a symmetric positive definite 3x3 matrix by an unrolled LDLᵀ
/// factorisation (no allocation, no square roots).
///
/// Returns `None` if an entry of `m` or `b` is not finite, if `m` is not symmetric (relative
/// tolerance 1e-10 of its largest entry, to accept round-off), if a pivot is not positive
/// (not positive definite), or if the solution is not finite.
#[inline]
pub fn solve_spd(m: &Mat3, b: &Vec3) -> Option<Vec3> {
    if !m.iter().all(|x| x.is_finite()) || !b.iter().all(|x| x.is_finite()) {
        return None;
    }
    let (a11, a21, a31) = (m[(0, 0)], m[(1, 0)], m[(2, 0)]);
    let (a22, a32, a33) = (m[(1, 1)], m[(2, 1)], m[(2, 2)]);
    let scale = m.amax();
    let tol = 1e-10 * scale;
    if (a21 - m[(0, 1)]).abs() > tol
        || (a31 - m[(0, 2)]).abs() > tol
        || (a32 - m[(1, 2)]).abs() > tol
    {
        return None;
    }
    Ldlt::new(a11, a21, a31, a22, a32, a33)?.solve(b)
}

/// The LDLᵀ factors of a symmetric 3x3 matrix (unit lower L, diagonal D), with
/// positive finite pivots: [`solve_spd`] without its checks of the inputs, for callers
/// whose matrix is symmetric by construction. Non-finite inputs still give `None` (a
/// non-finite entry of the matrix fails a pivot or reaches the solution, a non-finite
/// right-hand side reaches x3), so the result is that of [`solve_spd`].
#[derive(Clone, Copy, Debug)]
struct Ldlt {
    /// The pivots d1, d2, d3 of D.
    d: [f64; 3],
    /// L's entries below the diagonal: l21, l31, l32.
    l: [f64; 3],
}

impl Ldlt {
    /// Factors the matrix of lower triangle `a11; a21 a22; a31 a32 a33`; `None` if a
    /// pivot is not positive and finite.
    #[inline]
    fn new(a11: f64, a21: f64, a31: f64, a22: f64, a32: f64, a33: f64) -> Option<Self> {
        let d1 = a11;
        if !pivot_ok(d1) {
            return None;
        }
        let l21 = a21 / d1;
        let l31 = a31 / d1;
        let d2 = a22 - l21 * a21;
        if !pivot_ok(d2) {
            return None;
        }
        let l32 = (a32 - l31 * a21) / d2;
        let d3 = a33 - l31 * a31 - l32 * l32 * d2;
        if !pivot_ok(d3) {
            return None;
        }
        Some(Self {
            d: [d1, d2, d3],
            l: [l21, l31, l32],
        })
    }

    /// The factors of M, symmetric by construction (`mass_t` writes m12, m13, m23 once
    /// for both triangles), from its lower triangle.
    #[inline]
    fn of_mass(m: &Mat3) -> Option<Self> {
        Self::new(
            m[(0, 0)],
            m[(1, 0)],
            m[(2, 0)],
            m[(1, 1)],
            m[(2, 1)],
            m[(2, 2)],
        )
    }

    /// x of `L D Lᵀ x = b`; `None` if x is not finite.
    #[inline]
    fn solve(&self, b: &Vec3) -> Option<Vec3> {
        let ([d1, d2, d3], [l21, l31, l32]) = (self.d, self.l);
        // L y = b, D z = y, Lᵀ x = z.
        let y1 = b[0];
        let y2 = b[1] - l21 * y1;
        let y3 = b[2] - l31 * y1 - l32 * y2;
        let x3 = y3 / d3;
        let x2 = y2 / d2 - l32 * x3;
        let x1 = y1 / d1 - l21 * x2 - l31 * x3;
        (finite(x1) && finite(x2) && finite(x3)).then(|| Vec3::new(x1, x2, x3))
    }
}

/// A usable LDLᵀ pivot: positive and finite (NaN and ±inf fail).
///
/// Two comparisons: LLVM folds `d > 0.0 && d.is_finite()` into a floating-point class
/// test ("positive normal or subnormal") that it lowers to about twenty integer
/// instructions, for each of the twelve pivots of an RK4 step, where the C's
/// `d > 0.0` is one comparison. For a d above zero, `d <= f64::MAX` is exactly
/// `d.is_finite()`.
#[inline]
fn pivot_ok(d: f64) -> bool {
    d > 0.0 && d <= f64::MAX
}

/// `x.is_finite()` as one comparison of |x| (NaN compares false), for the same reason
/// as [`pivot_ok`].
#[inline]
fn finite(x: f64) -> bool {
    x.abs() <= f64::MAX
}

/// Fault time profile γ(t), eq. (4): 0 for `t < time`, `1 - exp(-rate (t - time))` after.
///
/// A large `rate` is an abrupt fault, a small one incipient; `rate = f64::INFINITY` is an ideal
/// step (1 for `t >= time`, including `t == time`). `rate` is expected to be positive.
#[inline]
pub fn fault_profile(t: f64, time: f64, rate: f64) -> f64 {
    if t < time {
        0.0
    } else if rate == f64::INFINITY {
        1.0
    } else {
        // -expm1(-x) = 1 - exp(-x) without cancellation for incipient (small) rate * (t - time).
        -(-rate * (t - time)).exp_m1()
    }
}

/// What an actuator fault adds to the commanded torque of its actuator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaultKind {
    /// Healthy actuator.
    None,
    /// Additive torque: `δτ_i = value` (N m).
    Bias,
    /// Multiplicative: `δτ_i = value * τ0_i` (`value = -0.75` is a 75 % loss of effectiveness).
    Gain,
}

/// One actuator's fault: kind, onset `time` (s), `value`, and profile `rate` (1/s) of eq. (4).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorFault {
    pub kind: FaultKind,
    pub time: f64,
    pub value: f64,
    pub rate: f64,
}

impl ActuatorFault {
    /// A healthy actuator.
    pub const NONE: Self = Self {
        kind: FaultKind::None,
        time: 0.0,
        value: 0.0,
        rate: f64::INFINITY,
    };

    /// γ(t) δτ_i for commanded torque `tau0_i`.
    #[inline]
    pub fn torque(&self, t: f64, tau0_i: f64) -> f64 {
        match self.kind {
            FaultKind::None => 0.0,
            FaultKind::Bias => fault_profile(t, self.time, self.rate) * self.value,
            FaultKind::Gain => fault_profile(t, self.time, self.rate) * self.value * tau0_i,
        }
    }
}

/// Actuator fault scenario γ(t) δτ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FaultScenario {
    /// No fault.
    None,
    /// δτ1 of the study: bias `[12, 0, 0]` N m from t = 10 s, abrupt.
    Paper1,
    /// δτ2 as printed: actuator 2 gets `20 q1² + 15 q2² + 25 cos q1` from t = 10 s,
    /// actuator 3 gets `+0.75 τ0,3` from t = 20 s; abrupt.
    Paper2,
    /// δτ2 with actuator 3 getting `-0.75 τ0,3` (the "75 % partial loss" of the text).
    Paper2Loss,
    /// One fault per actuator.
    Custom([ActuatorFault; 3]),
}

impl FaultScenario {
    /// The onset time of each actuator's fault (`None`: healthy): where γ(t) δτ starts,
    /// a jump (abrupt faults) or a kink (incipient ones) of the dynamics in time, which
    /// a variable-step solver should stop at rather than step over.
    pub fn onsets(&self) -> [Option<f64>; 3] {
        match self {
            FaultScenario::None => [None; 3],
            FaultScenario::Paper1 => [Some(PAPER_FAULT_TIME_1), None, None],
            FaultScenario::Paper2 | FaultScenario::Paper2Loss => {
                [None, Some(PAPER_FAULT_TIME_1), Some(PAPER_FAULT_TIME_2)]
            }
            FaultScenario::Custom(f) => f.map(|a| (a.kind != FaultKind::None).then_some(a.time)),
        }
    }

    /// Fault torque γ(t) δτ per actuator at time `t`, state (q, q̇) and commanded torque τ0.
    /// (No preset depends on q̇; it is in the signature for state-dependent faults.)
    #[inline]
    pub fn torque(&self, t: f64, q: &Vec3, _qd: &Vec3, tau0: &Vec3) -> Vec3 {
        match self {
            FaultScenario::None => Vec3::zeros(),
            FaultScenario::Paper1 => Vec3::new(step(t, PAPER_FAULT_TIME_1) * PAPER1_BIAS, 0.0, 0.0),
            FaultScenario::Paper2 | FaultScenario::Paper2Loss => {
                let gain3 = if matches!(self, FaultScenario::Paper2) {
                    0.75
                } else {
                    -0.75
                };
                let d2 = step(t, PAPER_FAULT_TIME_1)
                    * (20.0 * q[0] * q[0] + 15.0 * q[1] * q[1] + 25.0 * q[0].cos());
                Vec3::new(0.0, d2, step(t, PAPER_FAULT_TIME_2) * gain3 * tau0[2])
            }
            FaultScenario::Custom(f) => Vec3::new(
                f[0].torque(t, tau0[0]),
                f[1].torque(t, tau0[1]),
                f[2].torque(t, tau0[2]),
            ),
        }
    }
}

/// Abrupt profile of the paper's presets.
#[inline]
fn step(t: f64, time: f64) -> f64 {
    fault_profile(t, time, f64::INFINITY)
}

/// Joint positions (rad) and velocities (rad/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    pub q: Vec3,
    pub qd: Vec3,
}

impl State {
    #[inline]
    pub fn new(q: Vec3, qd: Vec3) -> Self {
        Self { q, qd }
    }

    /// True if every component is finite.
    #[inline]
    pub fn is_finite(&self) -> bool {
        self.q.iter().chain(self.qd.iter()).all(|&x| finite(x))
    }
}

impl Default for State {
    fn default() -> Self {
        Self::new(Vec3::zeros(), Vec3::zeros())
    }
}

/// The state became non-finite (or the inertia matrix unusable) at `time`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diverged {
    pub time: f64,
}

impl fmt::Display for Diverged {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "PUMA560 state became non-finite at t = {} s", self.time)
    }
}

impl std::error::Error for Diverged {}

/// The simulated plant: rigid body, optionally the uncertainties (49)-(50), and faults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plant {
    /// Include F(q, q̇) + τd(q̇) in the dynamics.
    pub uncertainty: bool,
    pub faults: FaultScenario,
}

impl Plant {
    #[inline]
    pub const fn new(uncertainty: bool, faults: FaultScenario) -> Self {
        Self {
            uncertainty,
            faults,
        }
    }

    /// Torque the actuators deliver: τ0 + γ(t) δτ.
    #[inline]
    pub fn actuator_torque(&self, t: f64, q: &Vec3, qd: &Vec3, tau0: &Vec3) -> Vec3 {
        tau0 + self.faults.torque(t, q, qd, tau0)
    }

    /// q̈ from `M q̈ + V + G + (F + τd if uncertainty) = τ0 + γ δτ`, and the actuator torque
    /// τ0 + γ δτ. `Err` if M cannot be factorised or q̈ is not finite.
    #[inline]
    pub fn acceleration(
        &self,
        t: f64,
        state: &State,
        tau0: &Vec3,
    ) -> Result<(Vec3, Vec3), Diverged> {
        let (qdd, tau) = self.dynamics(t, state, tau0);
        match qdd {
            Some(qdd) => Ok((qdd, tau)),
            None => Err(Diverged { time: t }),
        }
    }

    /// [`Plant::acceleration`]'s q̈ (None: M not factorizable or q̈ not finite) and
    /// actuator torque; inlined into the RK4 stages, which use only q̈.
    #[inline(always)]
    fn dynamics(&self, t: f64, state: &State, tau0: &Vec3) -> (Option<Vec3>, Vec3) {
        let (q, qd) = (&state.q, &state.qd);
        let tr = Trig::new(q);
        let m = mass_t(&tr);
        let tau = self.actuator_torque(t, q, qd, tau0);
        let mut rhs = tau - velocity_t(&tr, qd) - gravity_t(&tr);
        if self.uncertainty {
            rhs -= friction_t(q[0], tr.s2, tr.c2, tr.s3, qd) + disturbance(qd);
        }
        (Ldlt::of_mass(&m).and_then(|f| f.solve(&rhs)), tau)
    }

    /// Advance from `t` by `h` with classic RK4 over [`substep_count`]`(h, max_step)` equal
    /// substeps, τ0 held constant (zero-order hold of the command); faults are evaluated at the
    /// stage times since γ(t) is part of the right-hand side.
    ///
    /// `Err(Diverged)` as soon as a stage or the state becomes non-finite: never a silent NaN.
    pub fn step(
        &self,
        t: f64,
        state: &State,
        tau0: &Vec3,
        h: f64,
        max_step: f64,
    ) -> Result<State, Diverged> {
        debug_assert!(h > 0.0 && max_step > 0.0, "h and max_step must be > 0");
        if h <= max_step {
            // One substep (every communication step of the FMU at its default
            // max_step): what the loop below does for n = 1 (dt = h / 1 = h,
            // t + 0 dt = t), without its divisions.
            let s = self.rk4(t, state, tau0, h)?;
            return if s.is_finite() {
                Ok(s)
            } else {
                Err(Diverged { time: t + h })
            };
        }
        let n = substep_count(h, max_step);
        let dt = h / n as f64;
        let mut s = *state;
        for k in 0..n {
            // t + k dt rather than accumulating dt, so the end time is t + h to rounding.
            let tk = t + k as f64 * dt;
            s = self.rk4(tk, &s, tau0, dt)?;
            if !s.is_finite() {
                return Err(Diverged { time: tk + dt });
            }
        }
        Ok(s)
    }

    #[inline]
    fn rk4(&self, t: f64, s: &State, tau0: &Vec3, dt: f64) -> Result<State, Diverged> {
        let half = 0.5 * dt;
        let acc = |tt: f64, st: &State| self.dynamics(tt, st, tau0).0.ok_or(Diverged { time: tt });
        let k1v = s.qd;
        let k1a = acc(t, s)?;
        let s2 = State::new(s.q + half * k1v, s.qd + half * k1a);
        let k2v = s2.qd;
        let k2a = acc(t + half, &s2)?;
        let s3 = State::new(s.q + half * k2v, s.qd + half * k2a);
        let k3v = s3.qd;
        let k3a = acc(t + half, &s3)?;
        let s4 = State::new(s.q + dt * k3v, s.qd + dt * k3a);
        let k4v = s4.qd;
        let k4a = acc(t + dt, &s4)?;
        let w = dt / 6.0;
        Ok(State::new(
            s.q + w * (k1v + 2.0 * (k2v + k3v) + k4v),
            s.qd + w * (k1a + 2.0 * (k2a + k3a) + k4a),
        ))
    }
}

/// Number of equal substeps `ceil(h / max_step)` (at least 1), with a relative tolerance of
/// 1e-9 so that a ratio a hair above an integer because of rounding (10.0000000001) does not
/// add a substep.
#[inline]
pub fn substep_count(h: f64, max_step: f64) -> usize {
    let r = h / max_step;
    let n = (r * (1.0 - 1e-9)).ceil();
    if n >= 1.0 {
        n as usize
    } else {
        1
    }
}
