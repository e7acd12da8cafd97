//! Tunable parameters through the C ABI of both packaged FMUs in the closed loop
//! (the interface page's master order): a retuned threshold, a fault injected by the
//! master, an invalid tuning refused without changing the run, a tuned value kept by
//! the FMU state, and fixed parameters still refused after initialization.

use fmi2_export::ffi::Fmi2Status;
use fmi2_host::{Fmu, Instance};

use compliance::raw_state;
use compliance::support::{initialized, logged};

const H: f64 = 1e-3;

fn fmus() -> &'static (Fmu, Fmu) {
    fmu_build::packaged_fmus()
}

fn started<'a>(fmu: &'a Fmu, name: &str, parameters: &[(&str, &str)]) -> Instance<'a> {
    initialized(fmu, name, 0.0, parameters)
}

/// The closed loop: the plant started on the reference (qd0[2] = -omega), the default
/// controller; `tune(k, t, plant, controller)` runs before the exchange at each t_k.
struct Loop<'a> {
    plant: Instance<'a>,
    ctrl: Instance<'a>,
    k: usize,
}

struct Record {
    /// The first time each joint's fault flag is raised after `from`.
    first_flag: [Option<f64>; 3],
    /// Every q and tau, as bits.
    trace: Vec<u64>,
}

impl<'a> Loop<'a> {
    fn new(plant_parameters: &[(&str, &str)], ctrl_parameters: &[(&str, &str)]) -> Loop<'a> {
        let (p, c) = fmus();
        let omega = (std::f64::consts::PI / 5.0).to_string();
        let mut pp: Vec<(&str, &str)> = vec![("qd0[2]", "")];
        pp.extend_from_slice(plant_parameters);
        let mut plant = p.instantiate("plant", false).unwrap();
        for (n, v) in &pp {
            let v = if *n == "qd0[2]" && v.is_empty() {
                format!("-{omega}")
            } else {
                v.to_string()
            };
            plant.set_by_name(n, &v).unwrap();
        }
        plant.setup_experiment(0.0, None).unwrap();
        plant.enter_initialization_mode().unwrap();
        plant.exit_initialization_mode().unwrap();
        Loop {
            plant,
            ctrl: started(c, "controller", ctrl_parameters),
            k: 0,
        }
    }

    /// Runs to `stop`, calling `tune` at every communication point first; flags are
    /// recorded from `from` on.
    fn run(
        &mut self,
        stop: f64,
        from: f64,
        mut tune: impl FnMut(f64, &mut Instance<'a>, &mut Instance<'a>),
    ) -> Record {
        let (p, c) = fmus();
        let y_vr: Vec<u32> = ["q", "qd"]
            .iter()
            .flat_map(|n| p.info.vr3(n).unwrap())
            .collect();
        let u_vr: Vec<u32> = ["q", "qd"]
            .iter()
            .flat_map(|n| c.info.vr3(n).unwrap())
            .collect();
        let tau_c = c.info.vr3("tau").unwrap();
        let tau_p = p.info.vr3("tau").unwrap();
        let flags = c.info.vr3("fault_detected").unwrap();
        let mut rec = Record {
            first_flag: [None; 3],
            trace: Vec::new(),
        };
        while (self.k as f64) * H < stop - 1e-9 {
            let t = self.k as f64 * H;
            tune(t, &mut self.plant, &mut self.ctrl);
            let mut y = [0.0; 6];
            self.plant.get_real(&y_vr, &mut y).unwrap();
            self.ctrl.set_real(&u_vr, &y).unwrap();
            let mut tau = [0.0; 3];
            self.ctrl.get_real(&tau_c, &mut tau).unwrap();
            let mut f = [false; 3];
            self.ctrl.get_boolean(&flags, &mut f).unwrap();
            if t >= from {
                for (i, raised) in f.iter().enumerate() {
                    if *raised && rec.first_flag[i].is_none() {
                        rec.first_flag[i] = Some(t);
                    }
                }
            }
            rec.trace
                .extend(y[..3].iter().chain(&tau).map(|x| x.to_bits()));
            self.plant.set_real(&tau_p, &tau).unwrap();
            self.plant.do_step(t, H).unwrap();
            self.ctrl.do_step(t, H).unwrap();
            self.k += 1;
        }
        rec
    }
}

fn set(c: &mut Instance<'_>, name: &str, value: &str) {
    c.set_by_name(name, value)
        .unwrap_or_else(|e| panic!("tuning {name} = {value}: {e}"));
}

/// Fault 1 of the paper (12 N.m on actuator 1 from t = 10 s) is flagged on joint 1;
/// with torque_threshold[1] raised to 1000 N.m at t = 9 s it is not.
#[test]
fn a_threshold_raised_during_the_run_silences_the_flag() {
    let plant = [("fault_scenario", "paper1")];
    let untuned = Loop::new(&plant, &[]).run(11.0, 9.0, |_, _, _| {});
    let flagged = untuned.first_flag[0].expect("paper1 is flagged on joint 1");
    assert!((10.0..10.05).contains(&flagged), "flagged at {flagged}");
    let tuned = Loop::new(&plant, &[]).run(11.0, 9.0, |t, _, c| {
        if t == 9.0 {
            set(c, "torque_threshold[1]", "1000");
        }
    });
    assert_eq!(
        tuned.first_flag, [None; 3],
        "no flag with a 1000 N.m threshold"
    );
    // The threshold changes the diagnosis only: the trajectory is the same.
    assert_eq!(tuned.trace, untuned.trace);
}

/// A custom fault injected by the master at t = 4 s (a 30 N.m bias on actuator 2,
/// set through fault[2].*): flagged on joint 2 within 50 ms, never on 1 or 3, and
/// nothing is flagged before.
#[test]
fn a_fault_injected_during_the_run_is_flagged_on_its_joint() {
    let mut l = Loop::new(&[("fault_scenario", "custom")], &[]);
    let before = l.run(4.0, 0.5, |_, _, _| {});
    assert_eq!(before.first_flag, [None; 3], "healthy until the injection");
    let after = l.run(5.0, 4.0, |t, p, _| {
        if t == 4.0 {
            set(p, "fault[2].time", "4");
            set(p, "fault[2].value", "30");
            set(p, "fault[2].kind", "bias");
        }
    });
    let t2 = after.first_flag[1].expect("the injected fault is flagged on joint 2");
    assert!((4.0..4.05).contains(&t2), "flagged at {t2}");
    assert_eq!(after.first_flag[0], None);
    assert_eq!(after.first_flag[2], None);
}

/// An invalid tuning (negative gains, a fault with rate 0, a hysteresis of 1.5) is
/// refused with fmi2Error and a message naming it, and the run goes on exactly as
/// without the attempt; a fixed parameter stays refused after initialization.
#[test]
fn an_invalid_tuning_is_refused_and_changes_nothing() {
    let plant = [("fault_scenario", "custom")];
    let reference = Loop::new(&plant, &[]).run(3.0, 0.0, |_, _, _| {});
    let mut refusals = Vec::new();
    let attempted = Loop::new(&plant, &[]).run(3.0, 0.0, |t, p, c| {
        if t == 1.0 {
            for (who, name, value) in [
                ("controller", "eta", "-1"),
                ("controller", "detection_hysteresis", "1.5"),
                ("controller", "K2", "-6"),
                ("plant", "fault[2].rate", "0"),
            ] {
                let inst = if who == "plant" { &mut *p } else { &mut *c };
                if name == "fault[2].rate" {
                    // The rate of a fault in force must be > 0: first a fault, then 0.
                    set(inst, "fault[2].kind", "bias");
                }
                inst.log.clear();
                let e = match inst.set_by_name(name, value) {
                    Err(fmi2_host::Error::Call(e)) => e,
                    other => panic!("{name} = {value}: an invalid tuning is refused: {other:?}"),
                };
                assert_eq!(e.status, Fmi2Status::Error, "{name} = {value}: {e}");
                assert!(logged(&e.log, &[name]), "the message names {name}: {e}");
                refusals.push(e);
                if name == "fault[2].rate" {
                    set(inst, "fault[2].kind", "none");
                }
            }
        }
    });
    assert_eq!(refusals.len(), 4);
    assert_eq!(
        attempted.trace, reference.trace,
        "the refused tunings changed the run"
    );

    // A fixed parameter after initialization: refused (as the standard says, the
    // instance is then in the error state).
    let (_, c) = fmus();
    let mut ctrl = started(c, "fixed", &[]);
    match ctrl.set_by_name("l", "11") {
        Err(fmi2_host::Error::Call(e)) => assert!(logged(&e.log, &["cannot be set"]), "{e}"),
        other => panic!("l is fixed: {other:?}"),
    }
    let mut ctrl = started(c, "fixed", &[]);
    assert!(ctrl.set_by_name("controller", "CTC").is_err());
}

/// A state deserialized from `bytes` restored into `c` (and freed).
fn restore_bytes(c: &Instance<'_>, bytes: &[u8]) {
    let (st, s) = raw_state::deserialize(c, bytes);
    assert_eq!(st, Fmi2Status::Ok, "{:?}", c.log.messages());
    raw_state::set_state(c, s);
    raw_state::free_state(c, s);
}

/// A state taken after a tuning carries the tuned values: restored into instances
/// initialized with the defaults (in memory and serialized), the run continues as
/// the tuned one did, and the tuned values read back.
#[test]
fn the_fmu_state_keeps_tuned_values() {
    let plant = [("fault_scenario", "custom")];
    let tune = |t: f64, p: &mut Instance<'_>, c: &mut Instance<'_>| {
        if t == 0.5 {
            set(c, "K1", "8");
            set(c, "torque_threshold[2]", "3");
            set(p, "fault[2].kind", "bias");
            set(p, "fault[2].time", "0.6");
            set(p, "fault[2].value", "15");
        }
    };
    let mut tuned = Loop::new(&plant, &[]);
    tuned.run(1.0, 0.0, tune);
    let (ps, cs) = (
        raw_state::get_state(&tuned.plant),
        raw_state::get_state(&tuned.ctrl),
    );
    let (pb, cb) = (
        raw_state::serialize(&tuned.plant, ps),
        raw_state::serialize(&tuned.ctrl, cs),
    );
    let expected = tuned.run(1.5, 0.0, |_, _, _| {});

    // In memory, into the same instances.
    raw_state::set_state(&tuned.plant, ps);
    raw_state::set_state(&tuned.ctrl, cs);
    tuned.k = 1000;
    let again = tuned.run(1.5, 0.0, |_, _, _| {});
    assert_eq!(again.trace, expected.trace, "in-memory state");

    // Serialized, into fresh instances with the default values.
    let mut fresh = Loop::new(&plant, &[]);
    restore_bytes(&fresh.plant, &pb);
    restore_bytes(&fresh.ctrl, &cb);
    fresh.k = 1000;
    let mut k1 = [0.0];
    let vr = fmus().1.info.vr("K1").unwrap();
    fresh.ctrl.get_real(&[vr], &mut k1).unwrap();
    assert_eq!(k1[0], 8.0, "the tuned K1 is restored");
    let restored = fresh.run(1.5, 0.0, |_, _, _| {});
    assert_eq!(restored.trace, expected.trace, "serialized state");
    assert_eq!(restored.first_flag, expected.first_flag);
    let untuned = Loop::new(&plant, &[]).run(1.5, 0.0, |_, _, _| {});
    assert_ne!(
        untuned.trace[1000 * 6..],
        expected.trace[..],
        "the tuning acts"
    );
}
