//! Independent outputs, through the C ABI of the packaged plant: an output is
//! computed only when it (or what it depends on) is read, so the plant's angles and
//! velocities stay readable whatever the torque input; a torque the dynamics cannot
//! take fails the read of qdd / tau_actual, or the next step, and nothing else.

use fmi2_export::ffi::Fmi2Status;
use fmi2_host::{Fmu, Instance};

use compliance::support::{initialized, logged};

const H: f64 = 1e-3;

fn plant() -> &'static Fmu {
    &fmu_build::packaged_fmus().0
}

fn started<'a>(fmu: &'a Fmu, parameters: &[(&str, &str)]) -> Instance<'a> {
    initialized(fmu, "plant", 0.0, parameters)
}

#[test]
fn q_and_qd_are_readable_whatever_the_torque() {
    let fmu = plant();
    let v = |n: &str| fmu.info.vr3(n).unwrap();
    let (tau, q, qd, qdd, tau_actual) = (v("tau"), v("q"), v("qd"), v("qdd"), v("tau_actual"));
    let mut c = started(fmu, &[("q0[2]", "0.3"), ("qd0[1]", "0.5")]);
    // Some motion first, reading only the state as a closed loop does.
    c.set_real(&tau, &[10.0, 5.0, -3.0]).unwrap();
    for k in 0..20 {
        c.do_step(k as f64 * H, H).unwrap();
        c.get_real(&q, &mut [0.0; 3]).unwrap();
    }
    let t = 20.0 * H;
    let (mut q_ok, mut qd_ok) = ([0.0; 3], [0.0; 3]);
    c.get_real(&q, &mut q_ok).unwrap();
    c.get_real(&qd, &mut qd_ok).unwrap();

    // A torque the dynamics cannot take: q and qd read as before, bit for bit.
    c.set_real(&tau, &[f64::MAX; 3]).unwrap();
    let (mut q_now, mut qd_now) = ([0.0; 3], [0.0; 3]);
    c.get_real(&q, &mut q_now)
        .expect("q does not depend on tau");
    c.get_real(&qd, &mut qd_now)
        .expect("qd does not depend on tau");
    assert_eq!(q_now, q_ok);
    assert_eq!(qd_now, qd_ok);

    // The acceleration and the delivered torque do depend on it: refused, with a message.
    for (vrs, name) in [(qdd, "qdd"), (tau_actual, "tau_actual")] {
        let e = c
            .get_real(&vrs, &mut [0.0; 3])
            .expect_err("the dynamics of DBL_MAX N.m");
        assert_eq!(e.status, Fmi2Status::Discard, "{name}: {e}");
        assert!(
            logged(&e.log, &["logStatusDiscard", "fmi2GetReal"]),
            "{name}: a message says why: {:?}",
            e.log
        );
        c.log.clear();
    }
    // A read of q together with qdd is refused as a whole (nothing is written), and
    // the refusal changes nothing: q alone still reads, the instance is usable.
    let both = [q[0], qdd[0]];
    let mut out = [-7.0; 2];
    assert!(c.get_real(&both, &mut out).is_err());
    c.get_real(&q, &mut q_now).unwrap();
    assert_eq!(q_now, q_ok);

    // Back to a sane torque: everything reads and the run goes on.
    c.set_real(&tau, &[10.0, 5.0, -3.0]).unwrap();
    let mut a = [0.0; 3];
    c.get_real(&qdd, &mut a).expect("qdd of a sane torque");
    assert!(a.iter().all(|x| x.is_finite()));
    c.do_step(t, H).expect("the run goes on");

    // The failure of a step belongs to the step: DBL_MAX stepped is discarded.
    c.set_real(&tau, &[f64::MAX; 3]).unwrap();
    c.get_real(&q, &mut q_now).expect("q before the step");
    let e = c
        .do_step(t + H, H)
        .expect_err("DBL_MAX N.m cannot be integrated");
    assert_eq!(e.status, Fmi2Status::Discard, "{e}");
    // After the discard, q is that of the time reached.
    let mut q_after = [0.0; 3];
    c.get_real(&q, &mut q_after).unwrap();
    assert_eq!(q_after, q_now);
}

/// The closed loop reads only q and qd of the plant: the FMU loop gives exactly the
/// trajectory of the loop in Rust (which does not compute the plant's dynamics
/// outputs either) and of the plant with its acceleration read at every step too.
#[test]
fn reading_qdd_or_not_does_not_change_the_trajectory() {
    let fmu = plant();
    let v = |n: &str| fmu.info.vr3(n).unwrap();
    let (tau, q, qd, qdd) = (v("tau"), v("q"), v("qd"), v("qdd"));
    let run = |read_qdd: bool| {
        let mut c = started(fmu, &[("fault_scenario", "paper1")]);
        let mut trace = Vec::new();
        for k in 0..500 {
            let t = k as f64 * H;
            let (mut y, mut yd) = ([0.0; 3], [0.0; 3]);
            c.get_real(&q, &mut y).unwrap();
            c.get_real(&qd, &mut yd).unwrap();
            let u = [20.0 * (t * 7.0).sin(), 40.0 - y[1] * 10.0, -yd[2]];
            c.set_real(&tau, &u).unwrap();
            if read_qdd {
                c.get_real(&qdd, &mut [0.0; 3]).unwrap();
            }
            c.do_step(t, H).unwrap();
            trace.extend(y.iter().chain(&yd).map(|x| x.to_bits()));
        }
        trace
    };
    assert_eq!(run(false), run(true));
}
