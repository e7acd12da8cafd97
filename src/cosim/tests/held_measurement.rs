//! Aftc.fmu when the master reads its outputs before it sets the new measurement, as
//! the Jacobi masters of SSP do (`predict_held_measurement`), through the C ABI of the
//! packaged FMU.

use fmi2_host::{Fmu, Instance};

const H: f64 = 1e-3;

fn controller() -> &'static Fmu {
    &fmu_build::packaged_fmus().1
}

fn start<'a>(fmu: &'a Fmu, parameters: &[(&str, &str)]) -> Instance<'a> {
    let mut c = fmu.instantiate("controller", false).expect("instantiate");
    for (name, value) in parameters {
        c.set_by_name(name, value).expect("parameter");
    }
    c.setup_experiment(0.0, None).unwrap();
    c.enter_initialization_mode().unwrap();
    c.exit_initialization_mode().unwrap();
    c
}

/// The study's reference, which the default controller tracks: an arm on it.
fn arm(t: f64) -> [f64; 6] {
    let r = ftc::paper_reference(std::f64::consts::PI / 5.0, t);
    [r.q[0], r.q[1], r.q[2], r.qd[0], r.qd[1], r.qd[2]]
}

struct Vrs {
    inputs: [u32; 6],
    tau: [u32; 3],
    diagnosis: [u32; 9],
    detected: [u32; 3],
}

fn vrs(fmu: &Fmu) -> Vrs {
    let i = &fmu.info;
    let cat = |names: &[&str]| -> Vec<u32> {
        names
            .iter()
            .flat_map(|n| i.vr3(n).expect("interface name"))
            .collect()
    };
    Vrs {
        inputs: cat(&["q", "qd"]).try_into().unwrap(),
        tau: i.vr3("tau").unwrap(),
        diagnosis: cat(&["residual", "fault_estimate", "error"])
            .try_into()
            .unwrap(),
        detected: i.vr3("fault_detected").unwrap(),
    }
}

fn read(c: &mut Instance<'_>, v: &Vrs) -> ([f64; 3], [f64; 9], [bool; 3]) {
    let (mut tau, mut diag, mut det) = ([0.0; 3], [0.0; 9], [false; 3]);
    c.get_real(&v.tau, &mut tau).unwrap();
    c.get_real(&v.diagnosis, &mut diag).unwrap();
    c.get_boolean(&v.detected, &mut det).unwrap();
    (tau, diag, det)
}

/// Read before the new measurement is set: the command comes from the predicted position
/// (it is neither the command of the held position nor a repeat of the last one), the
/// diagnosis is the last measured sample's; set, the outputs are the measured sample's.
#[test]
fn a_read_before_the_measurement_predicts_the_command_and_keeps_the_diagnosis() {
    let fmu = controller();
    let v = vrs(fmu);
    let mut predicting = start(fmu, &[]);
    let mut holding = start(fmu, &[("predict_held_measurement", "false")]);
    let steps = 500;
    for k in 0..steps {
        let t = k as f64 * H;
        for c in [&mut predicting, &mut holding] {
            c.set_real(&v.inputs, &arm(t)).unwrap();
            c.get_real(&v.tau, &mut [0.0; 3]).unwrap();
            c.do_step(t, H).unwrap();
        }
    }
    let t = steps as f64 * H;
    // Jacobi order: the outputs at t with the inputs of t - H still set.
    let last = read(&mut predicting, &v);
    let held = read(&mut holding, &v);
    // ... and, for comparison, with the measurement of t.
    for c in [&mut predicting, &mut holding] {
        c.set_real(&v.inputs, &arm(t)).unwrap();
    }
    let fresh = read(&mut predicting, &v);
    assert_eq!(
        fresh,
        read(&mut holding, &v),
        "same state, same measurement"
    );
    let gap = |a: &[f64; 3], b: &[f64; 3]| (0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max);
    println!(
        "|tau(predicted) - tau(measured)| = {:.3e}, |tau(held) - tau(measured)| = {:.3e} N.m",
        gap(&last.0, &fresh.0),
        gap(&held.0, &fresh.0)
    );
    // The prediction is much closer to what the measurement gives than the held position.
    assert!(gap(&last.0, &fresh.0) < 0.2 * gap(&held.0, &fresh.0));
    assert_ne!(last.0, fresh.0);
    // The diagnosis of the predicted read is the one read at t - H after setting q(t - H):
    // run a third instance to t - H and read it there.
    let mut third = start(fmu, &[]);
    for k in 0..steps {
        let tk = k as f64 * H;
        third.set_real(&v.inputs, &arm(tk)).unwrap();
        if k + 1 == steps {
            let before = read(&mut third, &v);
            assert_eq!(before.1, last.1, "diagnosis of the last measured sample");
            assert_eq!(before.2, last.2);
        }
        third.get_real(&v.tau, &mut [0.0; 3]).unwrap();
        third.do_step(tk, H).unwrap();
    }
}

/// A master that never sets the measurement again: every read is of a held position, yet
/// the steps advance on the position as set, so the controller does not coast on its own
/// prediction; its state is the same as with the prediction off.
#[test]
fn steps_advance_on_the_measurement_as_set() {
    let fmu = controller();
    let v = vrs(fmu);
    let q = [0.1, -0.2, 0.3, 0.0, 0.0, 0.0];
    let mut a = start(fmu, &[]);
    let mut b = start(fmu, &[("predict_held_measurement", "false")]);
    for c in [&mut a, &mut b] {
        c.set_real(&v.inputs, &q).unwrap();
    }
    for k in 0..2000 {
        let t = k as f64 * H;
        for c in [&mut a, &mut b] {
            c.get_real(&v.tau, &mut [0.0; 3]).unwrap();
            c.do_step(t, H).unwrap();
        }
    }
    // A new measurement: both compute the same sample from the same state.
    let moved = [0.1001, -0.2001, 0.3001, 0.0, 0.0, 0.0];
    for c in [&mut a, &mut b] {
        c.set_real(&v.inputs, &moved).unwrap();
    }
    assert_eq!(read(&mut a, &v), read(&mut b, &v));
}
