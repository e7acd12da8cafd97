//! The plant's kernels in Rust (`puma560`) and in plain C (c/puma560.c, the same
//! equations and libm calls), callable side by side. The benchmark
//! (`cargo bench -p kernel-bench`) times both; the tests check they compute the same.

use puma560::{FaultScenario, Plant, State, Vec3};

extern "C" {
    fn c_puma_acceleration(
        t: f64,
        q: *const f64,
        qd: *const f64,
        tau0: *const f64,
        qdd: *mut f64,
    ) -> i32;
    fn c_puma_rk4(
        t: f64,
        q: *const f64,
        qd: *const f64,
        tau0: *const f64,
        dt: f64,
        q_out: *mut f64,
        qd_out: *mut f64,
    ) -> i32;
}

/// The plant the C code implements: uncertainty on, fault `paper1`.
pub const PLANT: Plant = Plant::new(true, FaultScenario::Paper1);

/// The C forward dynamics.
#[inline(never)]
pub fn c_acceleration(t: f64, s: &State, tau0: &Vec3) -> Option<Vec3> {
    let mut out = [0.0; 3];
    // SAFETY: every pointer is to three f64s that live across the call.
    let r = unsafe {
        c_puma_acceleration(
            t,
            s.q.as_ptr(),
            s.qd.as_ptr(),
            tau0.as_ptr(),
            out.as_mut_ptr(),
        )
    };
    (r == 0).then(|| Vec3::from(out))
}

/// The C RK4 step.
#[inline(never)]
pub fn c_rk4(t: f64, s: &State, tau0: &Vec3, dt: f64) -> Option<State> {
    let (mut q, mut qd) = ([0.0; 3], [0.0; 3]);
    // SAFETY: as above.
    let r = unsafe {
        c_puma_rk4(
            t,
            s.q.as_ptr(),
            s.qd.as_ptr(),
            tau0.as_ptr(),
            dt,
            q.as_mut_ptr(),
            qd.as_mut_ptr(),
        )
    };
    (r == 0).then(|| State::new(Vec3::from(q), Vec3::from(qd)))
}

/// `Plant::acceleration` behind a call, as the C function is.
#[inline(never)]
pub fn rust_acceleration(t: f64, s: &State, tau0: &Vec3) -> Option<Vec3> {
    PLANT.acceleration(t, s, tau0).ok().map(|(a, _)| a)
}

/// `Plant::step` over one RK4 substep (h = max_step), behind a call.
#[inline(never)]
pub fn rust_rk4(t: f64, s: &State, tau0: &Vec3, dt: f64) -> Option<State> {
    PLANT.step(t, s, tau0, dt, dt).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// States along and off the reference, before and after the fault's onset.
    fn cases() -> Vec<(f64, State, Vec3)> {
        let mut v = Vec::new();
        for k in 0..200 {
            let x = k as f64 * 0.137;
            let t = k as f64 * 0.1;
            let q = Vec3::new(x.sin() - 1.0, (1.3 * x).cos(), 0.7 * (0.9 * x).sin());
            let qd = Vec3::new(0.5 * x.cos(), -0.6 * (2.0 * x).sin(), 1.1 * x.sin());
            let tau = Vec3::new(12.0 * x.cos(), -60.0 + 5.0 * x.sin(), 8.0 * (3.0 * x).cos());
            v.push((t, State::new(q, qd), tau));
        }
        v
    }

    #[test]
    fn c_and_rust_compute_the_same_dynamics() {
        for (t, s, tau) in cases() {
            let r = rust_acceleration(t, &s, &tau).expect("rust");
            let c = c_acceleration(t, &s, &tau).expect("c");
            // The same operations in the same order: equal but for contraction or
            // libm differences, which the tolerance would show.
            for i in 0..3 {
                assert!(
                    (r[i] - c[i]).abs() <= 1e-12 * (1.0 + r[i].abs()),
                    "{r} vs {c}"
                );
            }
            let r = rust_rk4(t, &s, &tau, 1e-3).expect("rust");
            let c = c_rk4(t, &s, &tau, 1e-3).expect("c");
            assert!((r.q - c.q).amax() <= 1e-13 && (r.qd - c.qd).amax() <= 1e-12);
        }
    }
}
