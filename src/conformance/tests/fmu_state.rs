//! FMU state of both packaged FMUs through their C ABI: get/set and restore,
//! serialization into another copy of the binary and into another process, damaged
//! bytes, and the states of the other phases (initialization mode, terminated).
//!
//! Runs of the same binary must agree to the bit: a restored state continues
//! exactly as the original did.

use conformance::adversary::{LegalCalls, Target};
use fmi2_export::ffi::Fmi2Status;
use fmi2_host::{Fmu, Instance};
use fmu_build::{FmuSpec, AFTC, PUMA560};
use std::ffi::{c_char, c_int, c_void};
use std::ptr::null_mut;

use compliance::raw_state::{deserialize, free_state, get_state, serialize, set_state};
use compliance::support::load;

const LAST_SUCCESSFUL_TIME: c_int = 2;
const TERMINATED: c_int = 3;
const H: f64 = 1e-3;

/// Non-default parameters, so that a restored state must carry them.
fn parameters(spec: &FmuSpec) -> &'static [(&'static str, &'static str)] {
    if spec.model_identifier() == "Puma560" {
        &[
            ("fault_scenario", "custom"),
            ("fault[1].kind", "bias"),
            ("fault[1].time", "0.25"),
            ("fault[1].value", "8"),
            ("fault[1].rate", "40"),
            ("q0[2]", "0.3"),
            ("max_step", "0.0005"),
        ]
    } else {
        &[("K1", "6"), ("filter_time", "0.02"), ("omega", "0.8")]
    }
}

fn initialized<'a>(fmu: &'a Fmu, spec: &FmuSpec, name: &str) -> Instance<'a> {
    let mut inst = fmu.instantiate(name, false).unwrap();
    for (n, v) in parameters(spec) {
        inst.set_by_name(n, v).unwrap();
    }
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst
}

fn target<'a>(fmu: &'a Fmu, spec: &FmuSpec) -> Target<'a> {
    Target::new(&fmu.functions, spec, fmu.resource_uri())
}

/// Steps `n` times from `t0` with the reference inputs; the outputs' bits.
fn drive(fmu: &Fmu, spec: &FmuSpec, inst: &Instance<'_>, t0: f64, n: usize) -> Vec<u64> {
    // SAFETY: a live instance of this FMU.
    unsafe { target(fmu, spec).drive(inst.component, t0, n) }
        .unwrap_or_else(|e| panic!("{e}: {:?}", inst.log.messages()))
}

#[track_caller]
fn assert_same(a: &[u64], b: &[u64], what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    if let Some(i) = (0..a.len()).find(|&i| a[i] != b[i]) {
        panic!(
            "{what}: first difference at word {i}: {:e} vs {:e}",
            f64::from_bits(a[i]),
            f64::from_bits(b[i])
        );
    }
}

fn last_time(inst: &Instance<'_>) -> f64 {
    let mut t = f64::NAN;
    let st = unsafe { (inst.f().fmi2GetRealStatus)(inst.component, LAST_SUCCESSFUL_TIME, &mut t) };
    assert_eq!(st, Fmi2Status::Ok, "{:?}", inst.log.messages());
    t
}

/// All computed Reals, as bits (read without stepping).
fn outputs(fmu: &Fmu, inst: &mut Instance<'_>) -> Vec<u64> {
    let vrs: Vec<u32> = fmu
        .info
        .variables
        .values()
        .filter(|v| v.causality == "output" && v.kind == fmi2_host::Kind::Real)
        .map(|v| v.value_reference)
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    let mut y = vec![0.0; vrs.len()];
    inst.get_real(&vrs, &mut y).unwrap();
    y.iter().map(|x| x.to_bits()).collect()
}

/// A state after 150 steps, the continuation of 250 steps from it, and its bytes.
struct Recorded {
    t: f64,
    bytes: Vec<u8>,
    continuation: Vec<u64>,
}

fn record(fmu: &Fmu, spec: &FmuSpec) -> Recorded {
    let inst = initialized(fmu, spec, "record");
    drive(fmu, spec, &inst, 0.0, 150);
    let t = last_time(&inst);
    let s = get_state(&inst);
    let bytes = serialize(&inst, s);
    free_state(&inst, s);
    let continuation = drive(fmu, spec, &inst, t, 250);
    Recorded {
        t,
        bytes,
        continuation,
    }
}

// ---------------------------------------------------------------------------

fn get_set_restore(spec: FmuSpec) {
    let fmu = load(&spec);
    let mut inst = initialized(&fmu, &spec, "restore");
    drive(&fmu, &spec, &inst, 0.0, 150);
    let t = last_time(&inst);
    let at_t = outputs(&fmu, &mut inst);
    let s = get_state(&inst);
    let first = drive(&fmu, &spec, &inst, t, 250);
    set_state(&inst, s);
    assert_eq!(last_time(&inst), t, "the time is restored");
    assert_same(
        &outputs(&fmu, &mut inst),
        &at_t,
        "outputs right after the restore",
    );
    let second = drive(&fmu, &spec, &inst, t, 250);
    assert_same(&second, &first, "continuation after fmi2SetFMUstate");

    // Out of the error state: an illegal call, then the state.
    let st = unsafe { (inst.f().fmi2EnterInitializationMode)(inst.component) };
    assert_eq!(st, Fmi2Status::Error);
    set_state(&inst, s);
    let third = drive(&fmu, &spec, &inst, t, 250);
    assert_same(
        &third,
        &first,
        "continuation after restoring out of the error state",
    );

    // Into another instance of the same FMU, which never ran.
    let other = fmu.instantiate("other", false).unwrap();
    set_state(&other, s);
    let fourth = drive(&fmu, &spec, &other, t, 250);
    assert_same(&fourth, &first, "continuation in another instance");

    // Overwritten in place, then restored again.
    let mut s2 = s;
    let st = unsafe { (inst.f().fmi2GetFMUstate)(inst.component, &mut s2) };
    assert_eq!(st, Fmi2Status::Ok);
    assert_eq!(s2, s, "a state given back is overwritten in place");
    let t2 = last_time(&inst);
    let fifth = drive(&fmu, &spec, &inst, t2, 100);
    set_state(&inst, s2);
    assert_same(
        &drive(&fmu, &spec, &inst, t2, 100),
        &fifth,
        "second restore",
    );
    free_state(&inst, s2);
}

#[test]
fn get_set_restore_is_bit_identical_puma560() {
    get_set_restore(PUMA560);
}

#[test]
fn get_set_restore_is_bit_identical_aftc() {
    get_set_restore(AFTC);
}

fn serialized_into_another_copy(spec: FmuSpec) {
    let fmu = load(&spec);
    let rec = record(&fmu, &spec);
    // A second load of the same file: another folder, another dlopened copy.
    let copy = load(&spec);
    assert_ne!(copy.dir, fmu.dir);
    let fresh = copy.instantiate("fresh", false).unwrap();
    let (st, s) = deserialize(&fresh, &rec.bytes);
    assert_eq!(st, Fmi2Status::Ok, "{:?}", fresh.log.messages());
    set_state(&fresh, s);
    assert_eq!(last_time(&fresh), rec.t);
    let continued = drive(&copy, &spec, &fresh, rec.t, 250);
    assert_same(
        &continued,
        &rec.continuation,
        "continuation in another copy",
    );
    // Serialization is deterministic and deserialization loses nothing.
    assert_eq!(serialize(&fresh, s), rec.bytes, "re-serialized bytes");
    free_state(&fresh, s);
}

#[test]
fn serialized_state_continues_in_another_copy_puma560() {
    serialized_into_another_copy(PUMA560);
}

#[test]
fn serialized_state_continues_in_another_copy_aftc() {
    serialized_into_another_copy(AFTC);
}

/// Runs fmu-state-tool on `bytes`: its exit code, stdout and stderr.
fn tool(spec: &FmuSpec, bytes: &[u8], steps: usize, tag: &str) -> (i32, String, String) {
    let dir = std::env::temp_dir().join(format!(
        "fmu-state-{}-{}-{tag}",
        spec.model_identifier(),
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("state.bin");
    std::fs::write(&file, bytes).unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_fmu-state-tool"))
        .arg(fmu_build::fmu_path(spec))
        .arg(&file)
        .arg(steps.to_string())
        .output()
        .expect("fmu-state-tool runs");
    let _ = std::fs::remove_dir_all(&dir);
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn serialized_into_another_process(spec: FmuSpec) {
    let fmu = load(&spec);
    let rec = record(&fmu, &spec);
    let (code, stdout, stderr) = tool(&spec, &rec.bytes, 250, "good");
    assert_eq!(code, 0, "fmu-state-tool failed: {stderr}");
    let bits: Vec<u64> = stdout
        .lines()
        .map(|l| u64::from_str_radix(l, 16).expect("hex words"))
        .collect();
    assert_same(&bits, &rec.continuation, "continuation in another process");
    // The other process refuses damaged bytes with the FMU's message.
    let mut damaged = rec.bytes.clone();
    let mid = damaged.len() / 2;
    damaged[mid] ^= 0x10;
    let (code, _, stderr) = tool(&spec, &damaged, 1, "damaged");
    assert_eq!(code, 2, "refused: {stderr}");
    assert!(
        stderr.contains("fmi2DeSerializeFMUstate: refused"),
        "{stderr}"
    );
}

#[test]
fn serialized_state_continues_in_another_process_puma560() {
    serialized_into_another_process(PUMA560);
}

#[test]
fn serialized_state_continues_in_another_process_aftc() {
    serialized_into_another_process(AFTC);
}

/// Deserializes `bytes` into the (possibly error-state) instance `inst`: must be
/// fmi2Error with a new logged message naming the function and `needle`.
#[track_caller]
fn assert_refused(inst: &Instance<'_>, bytes: &[u8], needle: &str, what: &str) {
    inst.log.clear();
    let (st, s) = deserialize(inst, bytes);
    assert_eq!(st, Fmi2Status::Error, "{what}: accepted");
    assert!(s.is_null(), "{what}: a state was made");
    let new = inst.log.messages();
    assert!(
        new.iter()
            .any(|m| m.contains("fmi2DeSerializeFMUstate: refused") && m.contains(needle)),
        "{what}: no message with {needle:?}: {new:?}"
    );
}

fn damaged_bytes(spec: FmuSpec, other: FmuSpec) {
    let fmu = load(&spec);
    let bytes = record(&fmu, &spec).bytes;
    let inst = fmu.instantiate("damaged", false).unwrap();
    let n = bytes.len();
    // Every truncation, and trailing garbage.
    for len in 0..n {
        assert_refused(&inst, &bytes[..len], "", &format!("truncated to {len}"));
    }
    for extra in [1usize, 7, 100] {
        let mut b = bytes.clone();
        b.resize(b.len() + extra, 0xa5);
        assert_refused(&inst, &b, "bytes", &format!("{extra} trailing bytes"));
    }
    // Every single bit flipped, at every byte.
    for at in 0..n {
        for bit in 0..8 {
            let mut b = bytes.clone();
            b[at] ^= 1 << bit;
            assert_refused(&inst, &b, "", &format!("bit {bit} of byte {at} flipped"));
        }
    }
    let mut magic = bytes.clone();
    magic[..8].copy_from_slice(b"FMI2XXXX");
    assert_refused(&inst, &magic, "magic", "wrong magic");
    for version in [0u32, 1, 2, 4, u32::MAX] {
        let mut b = bytes.clone();
        b[8..12].copy_from_slice(&version.to_le_bytes());
        assert_refused(&inst, &b, "version", &format!("version {version}"));
    }
    let mut size = bytes.clone();
    size[12..20].copy_from_slice(&(n as u64 + 1).to_le_bytes());
    assert_refused(&inst, &size, "header says", "size field");
    // A state of the other FMU, whole.
    let other_fmu = load(&other);
    let foreign = record(&other_fmu, &other).bytes;
    assert_refused(&inst, &foreign, "GUID", "the other FMU's state");
    // Still working: the good bytes are accepted by the same instance afterwards.
    let (st, s) = deserialize(&inst, &bytes);
    assert_eq!(st, Fmi2Status::Ok, "{:?}", inst.log.messages());
    free_state(&inst, s);
    // A null pointer with a size, and nothing at all.
    let mut s = null_mut();
    let st =
        unsafe { (inst.f().fmi2DeSerializeFMUstate)(inst.component, std::ptr::null(), n, &mut s) };
    assert_eq!(st, Fmi2Status::Error);
    assert!(s.is_null());
    assert!(!inst.log.messages().iter().any(|m| m.contains("panic")));
}

#[test]
fn damaged_serialized_states_are_refused_puma560() {
    damaged_bytes(PUMA560, AFTC);
}

#[test]
fn damaged_serialized_states_are_refused_aftc() {
    damaged_bytes(AFTC, PUMA560);
}

/// A state of one FMU handed to the other FMU's functions: refused, never read
/// as its own (the layer checks the state's GUID through a header of fixed layout).
#[test]
fn a_state_of_the_other_fmu_is_refused() {
    let (puma, aftc) = (load(&PUMA560), load(&AFTC));
    let p = initialized(&puma, &PUMA560, "puma");
    let a = initialized(&aftc, &AFTC, "aftc");
    for (owner, user) in [(&p, &a), (&a, &p)] {
        let s = get_state(owner);
        let f = user.f();
        let mut size = 0usize;
        let mut buf = vec![0u8; 4096];
        unsafe {
            assert_eq!((f.fmi2SetFMUstate)(user.component, s), Fmi2Status::Error);
            assert!(user
                .log
                .messages()
                .iter()
                .any(|m| m.contains("belongs to another FMU")));
            assert_eq!(
                (f.fmi2SerializedFMUstateSize)(user.component, s, &mut size),
                Fmi2Status::Error
            );
            assert_eq!(
                (f.fmi2SerializeFMUstate)(
                    user.component,
                    s,
                    buf.as_mut_ptr() as *mut c_char,
                    buf.len()
                ),
                Fmi2Status::Error
            );
            let mut q = s;
            assert_eq!(
                (f.fmi2FreeFMUstate)(user.component, &mut q),
                Fmi2Status::Error
            );
            assert_eq!(q, s, "not freed by the wrong FMU");
            // fmi2GetFMUstate given a foreign state makes a new one of its own.
            let mut r = s;
            assert_eq!((f.fmi2GetFMUstate)(user.component, &mut r), Fmi2Status::Ok);
            assert_ne!(r, s);
            assert_eq!((f.fmi2FreeFMUstate)(user.component, &mut r), Fmi2Status::Ok);
        }
        assert!(buf.iter().all(|b| *b == 0), "nothing was written");
        // The owner still has an intact state.
        set_state(owner, s);
        free_state(owner, s);
    }
    // A zeroed buffer is not a state either.
    let mut zero = vec![0u64; 512];
    let z = zero.as_mut_ptr() as *mut c_void;
    let st = unsafe { (a.f().fmi2SetFMUstate)(a.component, z) };
    assert_eq!(st, Fmi2Status::Error);
    let mut q = z;
    let st = unsafe { (a.f().fmi2FreeFMUstate)(a.component, &mut q) };
    assert_eq!(st, Fmi2Status::Error);
    assert!(zero.iter().all(|w| *w == 0));
}

fn other_phases(spec: FmuSpec) {
    let fmu = load(&spec);
    let copy = load(&spec);

    // Initialization mode: the state comes back in initialization mode, and exit
    // + run from there equals a run straight through.
    let mut inst = fmu.instantiate("init", false).unwrap();
    for (n, v) in parameters(&spec) {
        inst.set_by_name(n, v).unwrap();
    }
    inst.setup_experiment(0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    let s_init = get_state(&inst);
    let init_bytes = serialize(&inst, s_init);
    inst.exit_initialization_mode().unwrap();
    let straight = drive(&fmu, &spec, &inst, 0.0, 200);
    set_state(&inst, s_init);
    let st = unsafe { (inst.f().fmi2DoStep)(inst.component, 0.0, H, 1) };
    assert_eq!(st, Fmi2Status::Error, "no step in initialization mode");
    set_state(&inst, s_init);
    inst.exit_initialization_mode().unwrap();
    assert_same(
        &drive(&fmu, &spec, &inst, 0.0, 200),
        &straight,
        "from an initialization-mode state",
    );
    free_state(&inst, s_init);
    let fresh = copy.instantiate("init copy", false).unwrap();
    let (st, s) = deserialize(&fresh, &init_bytes);
    assert_eq!(st, Fmi2Status::Ok, "{:?}", fresh.log.messages());
    set_state(&fresh, s);
    free_state(&fresh, s);
    let mut fresh = fresh;
    fresh.exit_initialization_mode().unwrap();
    assert_same(
        &drive(&copy, &spec, &fresh, 0.0, 200),
        &straight[..],
        "a deserialized initialization-mode state in another copy",
    );

    // Instantiated: a state of a fresh instance restores a fresh instance.
    let inst0 = fmu.instantiate("instantiated", false).unwrap();
    let s0 = get_state(&inst0);
    let bytes0 = serialize(&inst0, s0);
    free_state(&inst0, s0);
    let fresh = copy.instantiate("instantiated copy", false).unwrap();
    let (st, s) = deserialize(&fresh, &bytes0);
    assert_eq!(st, Fmi2Status::Ok, "{:?}", fresh.log.messages());
    free_state(&fresh, s);

    // After fmi2Terminate: the state is terminated (no step, outputs and time as
    // at the end), in this instance and deserialized elsewhere; a state from before
    // the end brings a terminated instance back to stepping.
    let mut inst = initialized(&fmu, &spec, "terminate");
    let s_before = get_state(&inst);
    drive(&fmu, &spec, &inst, 0.0, 120);
    let t_end = last_time(&inst);
    let y_end = outputs(&fmu, &mut inst);
    inst.terminate().unwrap();
    let s_term = get_state(&inst);
    let term_bytes = serialize(&inst, s_term);
    free_state(&inst, s_term);
    for (name, target_fmu) in [("same copy", &fmu), ("other copy", &copy)] {
        let mut other = target_fmu.instantiate(name, false).unwrap();
        let (st, s) = deserialize(&other, &term_bytes);
        assert_eq!(st, Fmi2Status::Ok, "{name}: {:?}", other.log.messages());
        set_state(&other, s);
        free_state(&other, s);
        assert_eq!(last_time(&other), t_end, "{name}: time");
        let mut terminated = -1 as c_int;
        let st = unsafe {
            (other.f().fmi2GetBooleanStatus)(other.component, TERMINATED, &mut terminated)
        };
        assert_eq!(
            (st, terminated),
            (Fmi2Status::Ok, 0),
            "{name}: terminated by the master, not by a discard"
        );
        assert_same(
            &outputs(target_fmu, &mut other),
            &y_end,
            &format!("{name}: outputs"),
        );
        let st = unsafe { (other.f().fmi2DoStep)(other.component, t_end, H, 1) };
        assert_eq!(st, Fmi2Status::Error, "{name}: no step after terminate");
        assert!(other
            .log
            .messages()
            .iter()
            .any(|m| m.contains("terminated")));
    }
    set_state(&inst, s_before);
    let again = drive(&fmu, &spec, &inst, 0.0, 120);
    let reference = {
        let other = initialized(&fmu, &spec, "reference");
        drive(&fmu, &spec, &other, 0.0, 120)
    };
    assert_same(
        &again,
        &reference,
        "stepping again after restoring a state from before the end",
    );
    free_state(&inst, s_before);
}

#[test]
fn states_in_initialization_mode_and_after_terminate_puma560() {
    other_phases(PUMA560);
}

#[test]
fn states_in_initialization_mode_and_after_terminate_aftc() {
    other_phases(AFTC);
}

/// Crafted states (right size and checksum) that no fmi2GetFMUstate makes, found
/// by fuzzing (fuzz/corpus/deserialize_state/regression-*): a non-finite output,
/// which a state marked "outputs current" would hand back as is, and the fatal
/// state, which would leave the instance good for nothing but fmi2FreeInstance.
#[test]
fn crafted_states_with_valid_checksums_are_refused() {
    let fmu = load(&PUMA560);
    let bytes = record(&fmu, &PUMA560).bytes;
    let reseal = |mut b: Vec<u8>| {
        let n = b.len();
        let sum = fmi2_export::state::checksum(&b[..n - 8]);
        b[n - 8..].copy_from_slice(&sum.to_le_bytes());
        b
    };
    // The layout after the header: magic 8, version 4, size 8, GUID 8 + len.
    let guid_len = u64::from_le_bytes(bytes[20..28].try_into().unwrap()) as usize;
    let payload = 28 + guid_len;
    let inst = fmu.instantiate("crafted", false).unwrap();
    // The state code: 'fatal' (128) and 'step canceled' (16).
    for code in [128u32, 16] {
        let mut b = bytes.clone();
        b[payload..payload + 4].copy_from_slice(&code.to_le_bytes());
        assert_refused(
            &inst,
            &reseal(b),
            "no FMU state is ever taken",
            &format!("state {code}"),
        );
    }
    // The Reals follow: state 4, time 8, start 8, has-stop 1, stop 8, stale output
    // groups 8, terminated 1, count 8. q[1] (value reference 3) is an output.
    let reals = payload + 4 + 8 + 8 + 1 + 8 + 8 + 1 + 8;
    for bad in [f64::NAN, f64::INFINITY] {
        let mut b = bytes.clone();
        let at = reals + 3 * 8;
        b[at..at + 8].copy_from_slice(&bad.to_le_bytes());
        assert_refused(&inst, &reseal(b), "q[1]", &format!("q[1] = {bad}"));
    }
    // Stale bits of groups the FMU does not have (it has two).
    let mut b = bytes.clone();
    let stale = payload + 4 + 8 + 8 + 1 + 8;
    b[stale..stale + 8].copy_from_slice(&0b100u64.to_le_bytes());
    assert_refused(&inst, &reseal(b), "stale output groups", "group 2");
    // The same edits without resealing: the checksum (or the value check) refuses.
    let mut b = bytes.clone();
    b[payload..payload + 4].copy_from_slice(&128u32.to_le_bytes());
    assert_refused(&inst, &b, "", "unsealed");
    // And resealing alone changes nothing.
    let (st, s) = deserialize(&inst, &reseal(bytes.clone()));
    assert_eq!(st, Fmi2Status::Ok);
    free_state(&inst, s);
}

/// The importer's safe FMU-state API (`fmi2_host::FmuState`) on both FMUs: restore and
/// continue gives the same bits, serialized bytes restore in another instance, a
/// state is refused by an instance that did not make it, damaged bytes are refused.
#[test]
fn the_importers_safe_state_api() {
    for spec in [PUMA560, AFTC] {
        let fmu = load(&spec);
        let mut inst = initialized(&fmu, &spec, "safe-api");
        drive(&fmu, &spec, &inst, 0.0, 50);
        let state = inst.get_fmu_state().unwrap();
        let t = last_time(&inst);
        let first = drive(&fmu, &spec, &inst, t, 50);
        inst.set_fmu_state(&state).unwrap();
        let again = drive(&fmu, &spec, &inst, t, 50);
        assert_same(&first, &again, "restored");
        let bytes = inst.serialize_fmu_state(&state).unwrap();
        let mut other = initialized(&fmu, &spec, "safe-api-other");
        let copy = other.deserialize_fmu_state(&bytes).unwrap();
        other.set_fmu_state(&copy).unwrap();
        let there = drive(&fmu, &spec, &other, t, 50);
        assert_same(&first, &there, "in another instance");
        let err = other.set_fmu_state(&state).unwrap_err();
        assert!(err.log[0].contains("another instance"), "{err}");
        let err = inst
            .deserialize_fmu_state(&bytes[..bytes.len() - 1])
            .unwrap_err();
        assert_eq!(err.status, Fmi2Status::Error, "{err}");
        other.free_fmu_state(copy).unwrap();
        inst.free_fmu_state(state).unwrap();
    }
}
