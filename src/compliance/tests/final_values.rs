//! Final values: what fmi2GetReal returns after fmi2Terminate, through the C ABI of
//! both packaged FMUs, for outputs that were never read during the run. It must be
//! what a read just before fmi2Terminate returns (bit for bit).

use fmi2_host::{Fmu, Instance};

use compliance::support::initialized;

const H: f64 = 1e-3;
const STEPS: usize = 100;

fn started<'a>(fmu: &'a Fmu, parameters: &[(&str, &str)]) -> Instance<'a> {
    initialized(fmu, "final values", 0.0, parameters)
}

/// Every Real output's value reference, and every Boolean output's.
fn outputs(fmu: &Fmu) -> (Vec<u32>, Vec<u32>) {
    let mut reals = Vec::new();
    let mut booleans = Vec::new();
    let mut names: Vec<_> = fmu
        .info
        .variables
        .iter()
        .filter(|(_, v)| v.causality == "output")
        .collect();
    names.sort_by_key(|(n, _)| n.as_str());
    for (_, v) in names {
        match v.kind {
            fmi2_host::Kind::Boolean => booleans.push(v.value_reference),
            _ => reals.push(v.value_reference),
        }
    }
    (reals, booleans)
}

fn read(c: &mut Instance<'_>, (reals, booleans): &(Vec<u32>, Vec<u32>)) -> (Vec<u64>, Vec<bool>) {
    let mut y = vec![0.0; reals.len()];
    c.get_real(reals, &mut y).expect("read the Real outputs");
    let mut b = vec![false; booleans.len()];
    if !booleans.is_empty() {
        c.get_boolean(booleans, &mut b)
            .expect("read the Boolean outputs");
    }
    (y.iter().map(|x| x.to_bits()).collect(), b)
}

/// The plant with tau = (10, 5, -3) for 100 steps of 1 ms, nothing read: after
/// fmi2Terminate, q is where the arm went (not the start values), and every output
/// equals what a read just before fmi2Terminate gives.
#[test]
fn the_plant_reports_its_final_values_after_terminate() {
    let fmu = &fmu_build::packaged_fmus().0;
    let tau = fmu.info.vr3("tau").unwrap();
    let q = fmu.info.vr3("q").unwrap();
    let all = outputs(fmu);
    let run = |read_before: bool| {
        let mut c = started(fmu, &[]);
        c.set_real(&tau, &[10.0, 5.0, -3.0]).unwrap();
        for k in 0..STEPS {
            c.do_step(k as f64 * H, H).unwrap();
        }
        let before = read_before.then(|| read(&mut c, &all));
        c.terminate().unwrap();
        let after = read(&mut c, &all);
        let mut q_end = [0.0; 3];
        c.get_real(&q, &mut q_end).unwrap();
        (before, after, q_end)
    };
    let (_, unread, q_end) = run(false);
    let (before, after, _) = run(true);
    assert_final_values(before, &after, &unread);
    // The arm moved: 100 ms of 10 N.m on joint 1 from rest.
    assert!(
        q_end.iter().all(|x| *x != 0.0),
        "q after the run: {q_end:?}"
    );
}

/// The controller fed the reference trajectory for 100 steps, nothing read: after
/// fmi2Terminate, tau and the diagnosis are those of the last sample (the inputs
/// set last), equal to a read just before fmi2Terminate, and differ from the
/// command of an earlier sample.
#[test]
fn the_controller_reports_its_final_values_after_terminate() {
    let fmu = &fmu_build::packaged_fmus().1;
    let inputs: Vec<u32> = ["q", "qd"]
        .iter()
        .flat_map(|n| fmu.info.vr3(n).unwrap())
        .collect();
    let tau = fmu.info.vr3("tau").unwrap();
    let all = outputs(fmu);
    // An arm lagging the reference a little, so that the command changes every sample.
    let arm = |t: f64| {
        let r = ftc::paper_reference(std::f64::consts::PI / 5.0, t);
        [
            r.q[0] - 0.01,
            r.q[1] + 0.02,
            r.q[2],
            r.qd[0],
            r.qd[1],
            r.qd[2],
        ]
    };
    let run = |read_before: bool| {
        let mut c = started(fmu, &[]);
        let mut earlier = [0.0; 3];
        for k in 0..STEPS {
            let t = k as f64 * H;
            c.set_real(&inputs, &arm(t)).unwrap();
            if k == STEPS / 2 && read_before {
                c.get_real(&tau, &mut earlier).unwrap();
            }
            c.do_step(t, H).unwrap();
        }
        // The measurement at the final time, set but never read.
        c.set_real(&inputs, &arm(STEPS as f64 * H)).unwrap();
        let before = read_before.then(|| read(&mut c, &all));
        c.terminate().unwrap();
        let after = read(&mut c, &all);
        let mut tau_end = [0.0; 3];
        c.get_real(&tau, &mut tau_end).unwrap();
        (before, after, tau_end, earlier)
    };
    let (_, unread, tau_end, _) = run(false);
    let (before, after, _, earlier) = run(true);
    assert_final_values(before, &after, &unread);
    assert_ne!(
        tau_end, earlier,
        "the final command is not an earlier sample's"
    );
}

/// The values read after fmi2Terminate: those of a read just before it, and the
/// same whether anything was read earlier (`unread`: nothing was).
#[track_caller]
fn assert_final_values<T: PartialEq + std::fmt::Debug>(before: Option<T>, after: &T, unread: &T) {
    assert_eq!(
        before.as_ref(),
        Some(after),
        "a read after terminate repeats the read before"
    );
    assert_eq!(
        unread, after,
        "the final values do not depend on earlier reads"
    );
}
