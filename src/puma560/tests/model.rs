//! Structural properties of the rigid-body model: M SPD, V the Christoffel terms of M,
//! G the gradient of P, and the closed-form uncertainties.

mod common;

use common::{random_states, Rng};
use nalgebra::SymmetricEigen;
use puma560::constants::*;
use puma560::*;

/// Sample count for the randomized structural checks.
const N: usize = 10_000;

#[test]
fn mass_matrix_symmetric_positive_definite() {
    let mut rng = Rng::new(0x5eed_0001);
    let mut min_eig = f64::INFINITY;
    let mut max_eig = 0.0_f64;
    for _ in 0..N {
        let q = rng.config();
        let m = mass_matrix(&q);
        // Built from one value per off-diagonal pair, so symmetry is exact, not approximate.
        assert_eq!(m, m.transpose(), "M not symmetric at {q:?}");
        let eig = SymmetricEigen::new(m).eigenvalues;
        min_eig = min_eig.min(eig.min());
        max_eig = max_eig.max(eig.max());
    }
    // The armature inertias (Im = 1.14, 4.71, 0.827) dominate the configuration-dependent
    // terms, so the smallest eigenvalue stays near m33 - m23²/m22 ≈ 1.1 (measured min 1.083,
    // max 7.755, cond < 7.2). 0.5 is far from 0 (cond < 40) yet leaves margin for unsampled q.
    println!("eigenvalues of M over {N} samples: min {min_eig:.6}, max {max_eig:.6}");
    assert!(min_eig > 0.5, "smallest eigenvalue {min_eig}");
    assert!(max_eig < 20.0, "largest eigenvalue {max_eig}");
}

#[test]
fn mass_matrix_depends_on_q2_q3_only() {
    let mut rng = Rng::new(7);
    for _ in 0..100 {
        let q = rng.config();
        let mut q1 = q;
        q1[0] += 1.234;
        assert_eq!(mass_matrix(&q), mass_matrix(&q1));
    }
}

/// ∂M/∂q_k by central differences, step `d`.
fn dm_dq(mass: &dyn Fn(&Vec3) -> Mat3, q: &Vec3, d: f64) -> [Mat3; 3] {
    core::array::from_fn(|k| {
        let mut qp = *q;
        let mut qm = *q;
        qp[k] += d;
        qm[k] -= d;
        (mass(&qp) - mass(&qm)) / (2.0 * d)
    })
}

/// Σ_jk Γ_ijk q̇j q̇k, Γ_ijk = ½(∂m_ij/∂q_k + ∂m_ik/∂q_j − ∂m_jk/∂q_i).
fn christoffel_terms(mass: &dyn Fn(&Vec3) -> Mat3, q: &Vec3, qd: &Vec3) -> Vec3 {
    let dm = dm_dq(mass, q, 1e-5);
    let mut v = Vec3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            for k in 0..3 {
                let gamma = 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]);
                v[i] += gamma * qd[j] * qd[k];
            }
        }
    }
    v
}

/// Largest |V - Σ Γ q̇ q̇| / (Σ|q̇j|)² over random states, per joint, and the largest
/// absolute error (N m).
fn max_christoffel_error(mass: &dyn Fn(&Vec3) -> Mat3, seed: u64) -> (Vec3, f64) {
    let mut worst = Vec3::zeros();
    let mut worst_abs = 0.0_f64;
    for (q, qd) in random_states(seed, N) {
        let err = velocity_terms(&q, &qd) - christoffel_terms(mass, &q, &qd);
        let scale = qd.abs().sum().powi(2);
        for i in 0..3 {
            worst[i] = worst[i].max(err[i].abs() / scale);
        }
        worst_abs = worst_abs.max(err.amax());
    }
    (worst, worst_abs)
}

#[test]
fn velocity_terms_are_christoffel_symbols_of_m() {
    // Error budget of the FD derivative with d = 1e-5: truncation d²/6 |∂³m| with
    // |∂³m| ≲ 8 Σ|I| ≈ 30 gives ~5e-10; round-off eps |m| / d ≈ 2.2e-16 * 8 / 1e-5 ≈ 2e-10.
    // Each Γ sums 3 such halves (≲ 1e-9), and |Σ_jk Γ q̇j q̇k| ≤ max|Γ| (Σ|q̇j|)², so the
    // normalised error must stay below ~1e-9; assert 1e-8 (measured ~8e-11).
    let (worst, worst_abs) = max_christoffel_error(&mass_matrix, 0x5eed_0002);
    println!(
        "max |V - ΣΓq̇q̇| / (Σ|q̇|)² per joint: {:?}; max absolute {worst_abs:e} N m",
        worst.as_slice()
    );
    assert!(worst.max() < 1e-8, "{worst:?}");
}

#[test]
fn christoffel_check_detects_i12_c2_misprint() {
    // The check must be sensitive to the known misprint m22 ∋ 2 I12 c2 (instead of c3):
    // it changes ∂m22/∂q2 and ∂m22/∂q3 by up to 2|I12| = 0.022, which the check resolves
    // by seven orders of magnitude.
    let mutant = |q: &Vec3| {
        let mut m = mass_matrix(q);
        m[(1, 1)] += 2.0 * I12 * (q[1].cos() - q[2].cos());
        m
    };
    let (worst, _) = max_christoffel_error(&mutant, 0x5eed_0003);
    println!("c2-misprint mutant error: {:?}", worst.as_slice());
    assert!(worst.max() > 1e-3, "{worst:?}");
}

#[test]
fn gravity_is_gradient_of_potential() {
    let mut rng = Rng::new(0x5eed_0004);
    let d = 1e-5;
    let mut worst = 0.0_f64;
    for _ in 0..N {
        let q = rng.config();
        let g = gravity(&q);
        for k in 0..3 {
            let mut qp = q;
            let mut qm = q;
            qp[k] += d;
            qm[k] -= d;
            let fd = (potential_energy(&qp) - potential_energy(&qm)) / (2.0 * d);
            worst = worst.max((fd - g[k]).abs());
        }
    }
    // |P| ≤ Σ|g_i| ≈ 47 N m: truncation d²/6 * 47 ≈ 8e-10, round-off eps * 47 / d ≈ 1e-9.
    println!("max |∂P/∂q - G|: {worst:e} N m");
    assert!(worst < 1e-8, "{worst}");
}

#[test]
fn rigid_body_matches_separate_functions() {
    for (q, qd) in random_states(0x5eed_0005, 1000) {
        let rb = rigid_body(&q, &qd);
        // Same code path on the same trigonometry: bitwise equal.
        assert_eq!(rb.m, mass_matrix(&q));
        assert_eq!(rb.v, velocity_terms(&q, &qd));
        assert_eq!(rb.g, gravity(&q));
        let k = kinetic_energy(&q, &qd);
        assert!((k - 0.5 * qd.dot(&(rb.m * qd))).abs() <= 1e-14 * k.max(1.0));
        assert!(k >= 0.0);
    }
}

#[test]
fn velocity_terms_match_printed_b_c_matrices() {
    // Independent transcription of equations.md (B and C as matrices) at a few states.
    for (q, qd) in random_states(0x5eed_0006, 1000) {
        let (s2, c2) = q[1].sin_cos();
        let (s3, c3) = q[2].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        let (s223, c223) = (2.0 * q[1] + q[2]).sin_cos();
        let b112 = 2.0
            * (-I3 * s2 * c2 + I5 * c223 + I7 * s23 * c23 - I12 * s223
                + 2.0 * I15 * s23 * c23
                + I16 * c223
                + I21 * s23 * c23
                + I22 * (1.0 - 2.0 * s23 * s23))
            + I10 * (1.0 - 2.0 * s23 * s23)
            + I11 * (1.0 - 2.0 * s2 * s2);
        let b113 = 2.0
            * (I5 * c2 * c23 + I7 * s23 * c23 - I12 * c2 * s23
                + 2.0 * I15 * s23 * c23
                + I16 * c2 * c23
                + I21 * s23 * c23
                + I22 * (1.0 - 2.0 * s23 * s23))
            + I10 * (1.0 - 2.0 * s23 * s23);
        let b123 = 2.0 * (-I8 * s23 + I13 * c23 + I18 * s23);
        let b223 = 2.0 * (-I12 * s3 + I5 * c3 + I16 * c3);
        let c12 = I4 * c2 - I8 * s23 - I9 * s2 + I13 * c23 + I18 * s23;
        let b = Mat3::new(b112, b113, b123, 0.0, 0.0, b223, 0.0, 0.0, 0.0);
        let c = Mat3::new(
            0.0,
            c12,
            b123 / 2.0,
            -b112 / 2.0,
            0.0,
            b223 / 2.0,
            -b113 / 2.0,
            -b223 / 2.0,
            0.0,
        );
        let w = Vec3::new(qd[0] * qd[1], qd[0] * qd[2], qd[1] * qd[2]);
        let u = qd.component_mul(&qd);
        let v = b * w + c * u;
        // Only the sin/cos(2q2+q3) identity and summation order differ: a few ulps of
        // terms ≲ 2 * 9 N m.
        assert!((v - velocity_terms(&q, &qd)).amax() < 1e-13, "{q:?} {qd:?}");
    }
}

#[test]
fn uncertainties_match_eqs_49_50() {
    let q = Vec3::new(0.3, -1.1, 2.0);
    let qd = Vec3::new(-0.7, 0.4, 1.9);
    let f = friction(&q, &qd);
    let f_ref = Vec3::new(
        0.5 * qd[0] + (3.0 * q[0]).sin(),
        1.3 * qd[1] - 1.8 * (2.0 * q[1]).sin(),
        -1.8 * qd[2] - 2.0 * q[2].sin(),
    );
    // sin 2q2 is computed as 2 s2 c2: equal to a few ulps.
    assert!((f - f_ref).amax() < 1e-14, "{f:?} vs {f_ref:?}");
    let d = disturbance(&qd);
    assert_eq!(
        d,
        Vec3::new(0.5 * qd[0].sin(), 1.1 * qd[1].sin(), 0.15 * qd[2].sin())
    );
}

#[test]
fn solve_spd_solves_and_rejects() {
    let mut rng = Rng::new(0x5eed_0007);
    for _ in 0..1000 {
        let m = mass_matrix(&rng.config());
        let b = rng.vec3(-100.0, 100.0);
        let x = solve_spd(&m, &b).expect("M is SPD");
        // cond(M) < 20 (see the eigenvalue test): backward-stable LDLᵀ leaves a residual of
        // a few eps * |M| |x|.
        assert!((m * x - b).amax() < 1e-12 * (1.0 + b.amax()), "{m} {b} {x}");
    }
    let b = Vec3::new(1.0, 2.0, 3.0);
    assert_eq!(solve_spd(&Mat3::identity(), &b), Some(b));
    // Indefinite, singular, asymmetric and non-finite inputs are refused.
    assert!(solve_spd(&Mat3::from_diagonal(&Vec3::new(1.0, -1.0, 1.0)), &b).is_none());
    assert!(solve_spd(&Mat3::from_diagonal(&Vec3::new(1.0, 0.0, 1.0)), &b).is_none());
    let mut asym = Mat3::identity();
    asym[(0, 1)] = 0.5;
    assert!(solve_spd(&asym, &b).is_none());
    let mut nan = Mat3::identity();
    nan[(2, 2)] = f64::NAN;
    assert!(solve_spd(&nan, &b).is_none());
    assert!(solve_spd(&Mat3::identity(), &Vec3::new(f64::INFINITY, 0.0, 0.0)).is_none());
    // Finite inputs whose solution overflows are refused too.
    assert!(solve_spd(&(Mat3::identity() * 1e-300), &Vec3::new(1e300, 0.0, 0.0)).is_none());
}

#[test]
fn acceleration_satisfies_equation_of_motion() {
    let mut rng = Rng::new(0x5eed_0008);
    for (i, faults) in [
        FaultScenario::None,
        FaultScenario::Paper1,
        FaultScenario::Paper2,
        FaultScenario::Paper2Loss,
    ]
    .into_iter()
    .enumerate()
    {
        for uncertainty in [false, true] {
            let plant = Plant::new(uncertainty, faults);
            for _ in 0..200 {
                let t = rng.uniform(0.0, 30.0);
                let s = State::new(rng.config(), rng.vec3(-3.0, 3.0));
                let tau0 = rng.vec3(-50.0, 50.0);
                let (qdd, tau) = plant.acceleration(t, &s, &tau0).unwrap();
                assert_eq!(tau, tau0 + faults.torque(t, &s.q, &s.qd, &tau0), "case {i}");
                let rb = rigid_body(&s.q, &s.qd);
                let mut lhs = rb.m * qdd + rb.v + rb.g;
                if uncertainty {
                    lhs += friction(&s.q, &s.qd) + disturbance(&s.qd);
                }
                // Torques up to ~300 N m (Paper2 on actuator 2), cond(M) < 20: 1e-11 is
                // ~100 eps of the largest term.
                assert!((lhs - tau).amax() < 1e-11 * (1.0 + tau.amax()), "case {i}");
            }
        }
    }
}
