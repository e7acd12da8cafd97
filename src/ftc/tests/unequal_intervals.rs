//! The controller's TDE over unequal sampling intervals: a closed loop with a toy plant
//! that is exactly the nominal model plus a constant disturbance torque, sampled at
//! intervals that alternate, the command held between samples.

use ftc::*;

mod support;
use support::study_super_twisting;

const OMEGA: f64 = std::f64::consts::PI / 5.0;

/// M = diag(2, 3, 4), V + G = 0.
fn toy(_q: &Vec3, _qd: &Vec3) -> (Mat3, Vec3) {
    (toy_m(), Vec3::zeros())
}

fn toy_m() -> Mat3 {
    Mat3::from_diagonal(&Vec3::new(2.0, 3.0, 4.0))
}

/// The disturbance torque (N m).
const D: Vec3 = Vec3::new(1.0, -2.0, 3.0);

/// AFTC with the FMU's default differentiator (Levant's gains for C = 2000 rad/s³, the
/// Taylor step, v1 as the acceleration) and residual filter (10 ms).
fn controller() -> Controller {
    let soed = Soed::levant(2000.0).with(SoedDiscretization::Taylor, SoedAcceleration::V1);
    Controller::new(ControllerConfig {
        law: Law::Aftc,
        surface: Surface::SECTION_V,
        reaching: study_super_twisting(),
        velocity: VelocitySource::Soed(soed),
        filter_time: 0.01,
        detection: Detection::Torque([5.0; 3]),
        detection_hysteresis: 0.0,
        q_resolution: 0.0,
    })
    .unwrap()
}

/// The closed loop on the reference for 6 s with `steps` in turn: the plant
/// `M q̈ = τ + D` integrated exactly over each interval (constant M, τ and D held).
/// Returns the time-weighted mean of the filtered residual H̄ over [2 s, 6 s] (each
/// sample's H̄ weighted by the interval its command is held over) and the RMSE of the
/// tracking error there.
fn run(steps: &[f64]) -> (Vec3, Vec3) {
    let ctl = controller();
    let r0 = paper_reference(OMEGA, 0.0);
    let (mut q, mut qd) = (r0.q, r0.qd);
    let mut st = ControllerState::new();
    let (mut t, mut dt) = (0.0, 0.0);
    let (mut sum, mut e2, mut span, mut n) = (Vec3::zeros(), Vec3::zeros(), 0.0, 0.0);
    let mut k = 0;
    while t < 6.0 {
        let r = paper_reference(OMEGA, t);
        let (o, next) = ctl
            .update(&toy, &st, &Measurement { q, qd }, &r, dt)
            .expect("the update succeeds");
        st = next;
        let h = steps[k % steps.len()];
        if t >= 2.0 {
            sum += o.residual * h;
            span += h;
            e2 += o.error.component_mul(&o.error);
            n += 1.0;
        }
        let a = toy_m().lu().solve(&(o.tau + D)).unwrap();
        q += qd * h + a * (0.5 * h * h);
        qd += a * h;
        t += h;
        dt = h;
        k += 1;
    }
    (sum / span, (e2 / n).map(f64::sqrt))
}

/// The TDE estimates `Δ = M⁻¹ D` (29): with the command held over each interval and the
/// model exact, the filtered residual's mean is `M⁻¹ D` whatever the steps. The SOED's
/// acceleration chatters (a few λ3 dt) and its chatter differs between the samples after
/// short and after long intervals; weighted in the residual filter by the interval that
/// ended rather than the one it acts over, it biases H̄. Measured: off by 2e-4 at fixed
/// 2 ms; 1/3 ms steps 4.9e-2 before (tracking RMSE 1.25e-3 rad), 2.7e-3 after (RMSE below
/// 1e-3); 1.0/1.1 ms steps 4.1e-2 before, 9.5e-4 after.
#[test]
fn tde_is_unbiased_under_alternating_steps() {
    let truth = toy_m().lu().solve(&D).unwrap();
    let mut failures = Vec::new();
    for steps in [
        &[2e-3][..],
        &[1e-3, 3e-3],
        &[1e-3, 1.1e-3],
        &[1e-3, 1e-3, 3e-3],
    ] {
        let (mean, rmse) = run(steps);
        let off = (mean - truth).abs();
        let e = |v: Vec3| format!("{:.2e}, {:.2e}, {:.2e}", v[0], v[1], v[2]);
        println!(
            "steps {steps:?}: mean H̄ {:.4?} (true {:.4?}), off by {}, tracking RMSE {}",
            mean.as_slice(),
            truth.as_slice(),
            e(off),
            e(rmse)
        );
        // Two lengths in turn: the step's prediction of the next interval is exact. Three
        // (1, 1, 3 ms): it misses two samples of three, re-stepped and re-weighted a
        // sample late (measured: 0.04 on joint 2; 0.17 to 0.21 before).
        let bound = if steps.len() == 3 { 0.05 } else { 0.01 };
        if off.max() >= bound {
            failures.push(format!(
                "steps {steps:?}: the TDE's mean is {} off M⁻¹ D",
                e(off)
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
