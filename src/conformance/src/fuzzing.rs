//! The fuzz harnesses, shared by the libFuzzer targets in `fuzz/` (which call the
//! models in-process, [`crate::inprocess`], so that coverage instrumentation sees the
//! layer), by the stable mutation fuzzer `fuzz-fmu` (`src/bin/fuzz-fmu.rs`, which
//! calls the packaged FMUs) and by the FMI 3.0 state fuzzing test:
//!
//! - [`deserialize_state`] (FMI 2.0) and [`deserialize_state3`] (FMI 3.0): the input
//!   is a serialized FMU state. It must be refused with Error and a message, or
//!   accepted; an accepted state must restore, answer with finite outputs, step or
//!   refuse to as the state machine says, and serialize to bytes that deserialize and
//!   serialize to themselves (the format is canonical).
//! - [`call_sequence`]: the input bytes are the choices of an
//!   [`crate::adversary::Driver`]: which function, which arguments. Every status is
//!   checked against the driver's model of the FMU.
//!
//! All panic on a violation (what a fuzzer reports as a crash).

use crate::adversary::fmi3::{Fmi3, Target3};
use crate::adversary::legal::Keep;
use crate::adversary::recorder::Recorder;
use crate::adversary::session::{Sequence, Version};
use crate::adversary::{ByteSource, Driver, LegalCalls, Status, Target};
use std::ffi::c_void;
use std::ptr::null_mut;

/// What the deserialization harness needs of an FMU besides its legal calls: the
/// message of a refused deserialization.
trait StateTarget: LegalCalls {
    const REFUSED: &'static str;
    /// A new Co-Simulation instance logging into `log`, and what it was given.
    fn fuzz_instance(&self, log: &Recorder) -> (*mut c_void, Keep) {
        match self.instantiate(c"fuzz", log) {
            Ok(instance) => instance,
            Err(e) => panic!("a valid instantiation: {e}"),
        }
    }
}

impl StateTarget for Target<'_> {
    const REFUSED: &'static str = "fmi2DeSerializeFMUstate: refused";
}

impl StateTarget for Target3<'_> {
    const REFUSED: &'static str = "fmi3DeserializeFMUState: refused";
}

/// Feeds `data` to fmi2DeSerializeFMUstate of `target` and checks what follows.
/// Returns the FMU's message when it refuses the bytes, None when it accepts them.
pub fn deserialize_state(target: &Target<'_>, data: &[u8]) -> Option<String> {
    deserialize(target, data)
}

/// [`deserialize_state`] for an FMI 3.0 FMU (fmi3DeserializeFMUState).
pub fn deserialize_state3(target: &Target3<'_>, data: &[u8]) -> Option<String> {
    deserialize(target, data)
}

/// Frees a state of the FMI 3.0 FMU of `target` (a sample state given to another
/// FMU's driver as foreign) through a new instance.
pub fn free_state3(target: &Target3<'_>, mut state: *mut c_void) {
    let log = Recorder::default();
    let (c, _keep) = target.fuzz_instance(&log);
    // SAFETY: a state of this FMU, freed once, through a live instance freed after.
    unsafe {
        assert_eq!(
            Fmi3::free_fmu_state(target.functions, c, &mut state),
            Status::Ok
        );
        Fmi3::free_instance(target.functions, c);
    }
}

fn deserialize<T: StateTarget>(target: &T, data: &[u8]) -> Option<String> {
    let f = target.functions();
    let log = Recorder::default();
    let (c, keep) = target.fuzz_instance(&log);
    let mut state = null_mut();
    // SAFETY: `data` holds data.len() bytes; `state` a live local.
    let st = unsafe { T::V::deserialize(f, c, data.as_ptr(), data.len(), &mut state) };
    let refusal = match st {
        Status::Error => {
            assert!(state.is_null(), "a refused state was made");
            let message = log.last_message();
            assert!(
                !message.contains("(panic)"),
                "the FMU panicked inside: {message}"
            );
            assert!(
                message.contains(T::REFUSED),
                "refused without a message: {message:?}"
            );
            Some(message)
        }
        Status::Ok => {
            // SAFETY: an accepted state of this live instance.
            unsafe { accepted(target, c, state, data, &log) };
            None
        }
        other => panic!("deserialization returned {other:?}"),
    };
    // SAFETY: freed once, before what it was given.
    unsafe { T::V::free_instance(f, c) };
    drop(keep);
    refusal
}

/// An accepted state: restore it and use it.
unsafe fn accepted<T: StateTarget>(
    target: &T,
    c: *mut c_void,
    mut state: *mut c_void,
    data: &[u8],
    log: &Recorder,
) {
    let f = target.functions();
    assert!(!state.is_null(), "OK without a state");
    // It serializes to bytes that deserialize and serialize to themselves (the
    // input itself may differ where it holds a value that means nothing, such as
    // the stop time of a state without one).
    let again = serialize::<T::V>(f, c, state);
    assert_eq!(
        again.len(),
        data.len(),
        "serialized size of an accepted state"
    );
    let mut copy = null_mut();
    let st = T::V::deserialize(f, c, again.as_ptr(), again.len(), &mut copy);
    assert_eq!(st, Status::Ok, "the FMU's own serialization is refused");
    assert!(
        serialize::<T::V>(f, c, copy) == again,
        "serialization is not a fixed point"
    );
    assert_eq!(T::V::free_fmu_state(f, c, &mut copy), Status::Ok);
    assert_eq!(
        T::V::set_fmu_state(f, c, state),
        Status::Ok,
        "restoring an accepted state"
    );
    // Outputs: OK with finite values, or a refusal the standard allows here.
    let (st, y) = target.outputs(c);
    match st {
        Status::Ok => assert!(y.iter().all(|x| x.is_finite()), "non-finite outputs {y:?}"),
        Status::Discard | Status::Error => {}
        other => panic!("reading the outputs returned {other:?}"),
    }
    // A step from the state's time: any outcome but a crash, a hang or Fatal.
    if let Some(t) = target.time(c) {
        assert!(t.is_finite());
        let (st, _) = target.do_step(c, t, 1e-3);
        assert!(
            matches!(st, Status::Ok | Status::Discard | Status::Error),
            "the step returned {st:?}"
        );
        if st == Status::Ok {
            let (st, y) = target.outputs(c);
            if st == Status::Ok {
                assert!(y.iter().all(|x| x.is_finite()), "non-finite outputs {y:?}");
            }
        }
    }
    // Deserializing again into the existing state overwrites it in place.
    let before = state;
    let st = T::V::deserialize(f, c, data.as_ptr(), data.len(), &mut state);
    assert_eq!(
        st,
        Status::Ok,
        "the same bytes a second time: {}",
        log.last_message()
    );
    assert_eq!(state, before, "deserialized in place");
    assert_eq!(T::V::free_fmu_state(f, c, &mut state), Status::Ok);
    assert!(state.is_null());
}

unsafe fn serialize<V: Version>(f: &V::Functions, c: *mut c_void, state: *mut c_void) -> Vec<u8> {
    let mut size = 0usize;
    assert_eq!(V::serialized_size(f, c, state, &mut size), Status::Ok);
    let mut bytes = vec![0u8; size];
    assert_eq!(
        V::serialize(f, c, state, bytes.as_mut_ptr(), size),
        Status::Ok
    );
    bytes
}

/// Runs the call sequence that `data` describes against `target`.
pub fn call_sequence(target: &Target<'_>, data: &[u8]) {
    let mut driver = Driver::new(target);
    let mut source = ByteSource::new(data);
    if let Err(v) = driver.run_sequence(&mut source, 4 * data.len().max(8)) {
        panic!("{v}");
    }
}
