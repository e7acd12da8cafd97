//! Several instances, reset, and FMU state.

use crate::common::*;

#[test]
fn instances_side_by_side_are_independent() {
    let fmu = load();
    let tau = vr3(&fmu, "tau");
    let mut a = initialized(&fmu, "a");
    let mut b = initialized(&fmu, "b");
    let mut c = initialized(&fmu, "c");
    let outs = outputs(&fmu);
    let (mut ya, mut yb, mut yc) = (vec![0.0; 12], vec![0.0; 12], vec![0.0; 12]);
    for k in 0..300 {
        let t = k as f64 * H;
        set3(&mut a, tau, tau_of(t));
        set3(&mut c, tau, [0.0; 3]); // c gets another input in between
        set3(&mut b, tau, tau_of(t));
        a.do_step(t, H).unwrap();
        c.do_step(t, H).unwrap();
        b.do_step(t, H).unwrap();
    }
    a.get_real(&outs, &mut ya).unwrap();
    b.get_real(&outs, &mut yb).unwrap();
    c.get_real(&outs, &mut yc).unwrap();
    assert_bits(&ya, &yb, "a and b");
    assert!(ya != yc, "c had another input");
    // Threads: one instance each, in parallel, identical results.
    let traces: Vec<Vec<f64>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|i| {
                let fmu = &fmu;
                scope.spawn(move || {
                    let mut inst = initialized(fmu, &format!("thread {i}"));
                    run_sine(&mut inst, 0.0, 300).1
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for t in &traces[1..] {
        assert_bits(t, &traces[0], "threads");
    }
    assert_bits(
        &traces[0][traces[0].len() - 12..],
        &ya,
        "thread vs sequential",
    );
}

#[test]
fn reset_returns_to_start_values() {
    let fmu = load();
    let (q, tau) = (vr3(&fmu, "q"), vr3(&fmu, "tau"));
    let mut fresh = initialized(&fmu, "fresh");
    let (_, fresh_trace) = run_sine(&mut fresh, 0.0, 100);

    let mut inst = initialized_with(
        &fmu,
        "reset",
        &[
            ("q0[2]", "0.7"),
            ("fault_scenario", "paper2"),
            ("uncertainty", "false"),
        ],
        5.0,
        None,
    );
    set3(&mut inst, tau, [3.0, 2.0, 1.0]);
    inst.do_step(5.0, 0.1).unwrap();
    inst.reset().unwrap();
    // Instantiated again: no reads, parameters settable, time back at 0.
    let mut y = [0.0];
    assert!(inst.get_real(&[q[0]], &mut y).is_err());
    inst.reset().unwrap();
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let (mut scenario, mut unc) = ([0], [true]);
    inst.get_integer(&[vr(&fmu, "fault_scenario")], &mut scenario)
        .unwrap();
    inst.get_boolean(&[vr(&fmu, "uncertainty")], &mut unc)
        .unwrap();
    assert_eq!(
        scenario[0],
        fmu.info.enum_value("fault_scenario", "none").unwrap()
    );
    assert!(unc[0], "uncertainty back to true");
    assert_eq!(get3(&mut inst, vr3(&fmu, "q0")), [0.0; 3]);
    assert_eq!(get3(&mut inst, tau), [0.0; 3]);
    inst.exit_initialization_mode().unwrap();
    assert_eq!(get3(&mut inst, q), [0.0; 3]);
    let (_, trace) = run_sine(&mut inst, 0.0, 100);
    assert_bits(&trace, &fresh_trace, "after reset vs fresh instance");
}

#[test]
fn fmu_state_get_set_is_bit_identical() {
    let fmu = load();
    let mut inst = initialized(&fmu, "state");
    let (t, _) = run_sine(&mut inst, 0.0, 200);
    let s = get_state(&inst);
    let (t1, first) = run_sine(&mut inst, t, 200);
    let st = unsafe { (inst.f().fmi2SetFMUstate)(inst.component, s) };
    assert_eq!(st, Fmi2Status::Ok);
    let (t2, second) = run_sine(&mut inst, t, 200);
    assert_eq!(t1, t2);
    assert_bits(&second, &first, "continuation after fmi2SetFMUstate");
    // Overwriting an existing state in place, then restoring it again.
    let mut s2 = s;
    let st = unsafe { (inst.f().fmi2GetFMUstate)(inst.component, &mut s2) };
    assert_eq!(st, Fmi2Status::Ok);
    assert_eq!(s2, s, "a state given back is overwritten in place");
    let (_, third) = run_sine(&mut inst, t2, 50);
    unsafe { (inst.f().fmi2SetFMUstate)(inst.component, s2) };
    let (_, fourth) = run_sine(&mut inst, t2, 50);
    assert_bits(&fourth, &third, "second restore");
    // A state restores the time and the outputs too.
    unsafe { (inst.f().fmi2SetFMUstate)(inst.component, s2) };
    assert_eq!(
        real_status(&inst, LAST_SUCCESSFUL_TIME),
        (Fmi2Status::Ok, t2)
    );
    free_state(&inst, s2);
    // Restoring out of a failed step (the point of FMU states).
    let tau = vr3(&fmu, "tau");
    let good = get_state(&inst);
    set3(&mut inst, tau, [1e300; 3]);
    assert_eq!(inst.do_step(t2, H).unwrap_err().status, Fmi2Status::Discard);
    unsafe { (inst.f().fmi2SetFMUstate)(inst.component, good) };
    let (_, after) = run_sine(&mut inst, t2, 50);
    assert_bits(&after, &third, "restored after a discarded step");
    // ... and out of the error state (FMI 2.0, 2.1.3: fmi2SetFMUstate after fmi2Error).
    assert_error(inst.set_real(&[vr(&fmu, "q0[1]")], &[1.0]), &["q0[1]"]);
    assert_error(inst.do_step(t2 + 50.0 * H, H), &["fmi2DoStep", "error"]);
    let st = unsafe { (inst.f().fmi2SetFMUstate)(inst.component, good) };
    assert_eq!(st, Fmi2Status::Ok);
    let (_, recovered) = run_sine(&mut inst, t2, 50);
    assert_bits(&recovered, &third, "restored after fmi2Error");
    free_state(&inst, good);
}

#[test]
fn serialized_state_continues_in_a_fresh_instance() {
    let fmu = load();
    let mut inst = initialized_with(
        &fmu,
        "serialize",
        &[
            ("fault_scenario", "paper1"),
            ("q0[1]", "0.3"),
            ("max_step", "0.0005"),
        ],
        9.9,
        None,
    );
    let (t, _) = run_sine(&mut inst, 9.9, 50);
    let s = get_state(&inst);
    let bytes = serialize(&inst, s);
    free_state(&inst, s);
    let (_, original) = run_sine(&mut inst, t, 200); // crosses the fault at 10 s

    // A fresh instance, of another copy of the binary (as another process would load).
    let other = load();
    for target in [&fmu, &other] {
        let mut fresh = target.instantiate("deserialized", false).unwrap();
        let (st, s) = deserialize(&fresh, &bytes);
        assert_eq!(st, Fmi2Status::Ok, "{:?}", fresh.log.messages());
        let st = unsafe { (fresh.f().fmi2SetFMUstate)(fresh.component, s) };
        assert_eq!(st, Fmi2Status::Ok, "{:?}", fresh.log.messages());
        free_state(&fresh, s);
        let (_, continued) = run_sine(&mut fresh, t, 200);
        assert_bits(
            &continued,
            &original,
            "continuation of a deserialized state",
        );
    }
    // Deserializing into an existing state overwrites it.
    let fresh = fmu.instantiate("deserialize in place", false).unwrap();
    let existing = get_state(&fresh);
    let (st, s) = deserialize_into(&fresh, &bytes, existing);
    assert_eq!(st, Fmi2Status::Ok);
    assert_eq!(s, existing);
    assert_eq!(
        serialize(&fresh, s),
        bytes,
        "serialization is deterministic"
    );
    free_state(&fresh, s);
}

#[test]
fn bad_serialized_states_are_refused() {
    let fmu = load();
    let mut a = initialized(&fmu, "bytes");
    run_sine(&mut a, 0.0, 10);
    let s = get_state(&a);
    let bytes = serialize(&a, s);
    // Wrong size given to fmi2SerializeFMUstate.
    let mut buf = vec![0u8; bytes.len() - 1];
    let st = unsafe {
        (a.f().fmi2SerializeFMUstate)(a.component, s, buf.as_mut_ptr() as *mut c_char, buf.len())
    };
    assert_raw_error(&a, st, &["fmi2SerializeFMUstate", "size"]);

    let guid = fmu.info.guid.as_bytes();
    let at = bytes
        .windows(guid.len())
        .position(|w| w == guid)
        .expect("the GUID is in the state");
    let mut wrong_guid = bytes.clone();
    wrong_guid[at + 1] = if wrong_guid[at + 1] == b'0' {
        b'1'
    } else {
        b'0'
    };
    let mut bad_magic = bytes.clone();
    bad_magic[0] ^= 0x20;
    let mut bad_version = bytes.clone();
    bad_version[8] = 0x7f;
    let mut trailing = bytes.clone();
    trailing.push(0);
    let cases: [(&str, &[u8], &str); 7] = [
        ("truncated", &bytes[..bytes.len() - 1], "refused"),
        ("half", &bytes[..bytes.len() / 2], "refused"),
        ("empty", &[], "magic"),
        ("magic", &bad_magic, "magic"),
        ("version", &bad_version, "version"),
        ("guid", &wrong_guid, "GUID"),
        ("trailing", &trailing, "refused"),
    ];
    for (what, data, needle) in cases {
        let fresh = fmu.instantiate(what, false).unwrap();
        let (st, s) = deserialize(&fresh, data);
        assert!(s.is_null(), "{what}: no state is made");
        assert_raw_error(&fresh, st, &["fmi2DeSerializeFMUstate", needle]);
    }
    free_state(&a, s);
}

#[test]
fn corrupted_values_in_a_state_are_refused() {
    // Two states that differ only in fault_scenario (1 and 2) locate its bytes.
    let fmu = load();
    let state_with = |scenario: &str| {
        let mut inst = fmu.instantiate("corrupt", false).unwrap();
        inst.set_by_name("fault_scenario", scenario).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        let s = get_state(&inst);
        let bytes = serialize(&inst, s);
        free_state(&inst, s);
        bytes
    };
    let (none, paper1) = (state_with("none"), state_with("paper1"));
    assert_eq!(none.len(), paper1.len());
    // The last 8 bytes are the checksum of the others (state format version 2).
    let body = none.len() - 8;
    let diff: Vec<usize> = (0..body).filter(|&i| none[i] != paper1[i]).collect();
    assert_eq!(diff.len(), 1, "only the enumeration's value differs");
    for bad in [0u8, 6, 0xff] {
        let mut corrupt = paper1.clone();
        corrupt[diff[0]] = bad;
        let fresh = fmu.instantiate("corrupt target", false).unwrap();
        let (st, s) = deserialize(&fresh, &corrupt);
        assert!(s.is_null());
        assert_eq!(st, Fmi2Status::Error);
        let log = fresh.log.messages();
        assert_logged(&log, &["fmi2DeSerializeFMUstate", "fault_scenario"]);
        assert!(!log.iter().any(|m| m.contains("panic")), "{log:?}");
    }
    // A Real parameter with a distinctive value locates its 8 bytes.
    let marker = 0.123_456_789_f64;
    let mut inst = fmu.instantiate("corrupt real", false).unwrap();
    inst.set_by_name("max_step", &marker.to_string()).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let s = get_state(&inst);
    let bytes = serialize(&inst, s);
    free_state(&inst, s);
    let at = bytes
        .windows(8)
        .position(|w| w == marker.to_le_bytes())
        .expect("max_step is in the state");
    for bad in [f64::NAN, f64::INFINITY, -1.0] {
        let mut corrupt = bytes.clone();
        corrupt[at..at + 8].copy_from_slice(&bad.to_le_bytes());
        let fresh = fmu.instantiate("corrupt real target", false).unwrap();
        let (st, s) = deserialize(&fresh, &corrupt);
        assert!(s.is_null());
        assert_raw_error(&fresh, st, &["fmi2DeSerializeFMUstate", "max_step"]);
    }
}
