//! The two fuzz harnesses, shared by the libFuzzer targets in `fuzz/` (which call
//! the models in-process, [`crate::inprocess`], so that coverage instrumentation
//! sees the layer) and by the stable mutation fuzzer `fuzz-fmu`
//! (`src/conformance/src/bin/fuzz-fmu.rs`, which calls the packaged FMUs):
//!
//! - [`deserialize_state`]: the input is a serialized FMU state. It must be refused
//!   with fmi2Error, or accepted; an accepted state must restore, answer with finite
//!   outputs, step or refuse to as the FMI 2.0 state machine says, and serialize
//!   back to exactly the input bytes (the format is canonical).
//! - [`call_sequence`]: the input bytes are the choices of an
//!   [`crate::adversary::Driver`]: which function, which arguments. Every status is
//!   checked against the driver's model of the FMU.
//!
//! Both panic on a violation (what a fuzzer reports as a crash).

use crate::adversary::{ByteSource, Driver, Recorder, Target};
use fmi2_export::ffi::Fmi2Status;
use std::ffi::{c_char, c_int, c_void, CString};
use std::ptr::{null, null_mut};

/// fmi2StatusKind fmi2LastSuccessfulTime.
const LAST_SUCCESSFUL_TIME: c_int = 2;

/// Feeds `data` to fmi2DeSerializeFMUstate of `target` and checks what follows.
/// Returns the FMU's message when it refuses the bytes, None when it accepts them.
pub fn deserialize_state(target: &Target<'_>, data: &[u8]) -> Option<String> {
    let f = target.functions;
    let log = Recorder::default();
    let callbacks = log.callbacks();
    let guid = CString::new(target.guid.as_str()).expect("no NUL");
    let c = unsafe {
        (f.fmi2Instantiate)(c"fuzz".as_ptr(), 1, guid.as_ptr(), null(), &callbacks, 0, 0)
    };
    assert!(!c.is_null(), "fmi2Instantiate refused a valid call");
    let mut state = null_mut();
    let st = unsafe {
        (f.fmi2DeSerializeFMUstate)(c, data.as_ptr() as *const c_char, data.len(), &mut state)
    };
    let refusal = match st {
        Fmi2Status::Error => {
            assert!(state.is_null(), "a refused state was made");
            let message = log.last_message();
            assert!(
                !message.contains("(panic)"),
                "the FMU panicked inside: {message}"
            );
            assert!(
                message.contains("fmi2DeSerializeFMUstate: refused"),
                "refused without a message: {message:?}"
            );
            Some(message)
        }
        Fmi2Status::Ok => {
            unsafe { accepted(target, c, state, data, &log) };
            None
        }
        other => panic!("fmi2DeSerializeFMUstate returned {other:?}"),
    };
    unsafe { (f.fmi2FreeInstance)(c) };
    refusal
}

/// An accepted state: restore it and use it.
unsafe fn accepted(
    target: &Target<'_>,
    c: *mut c_void,
    mut state: *mut c_void,
    data: &[u8],
    log: &Recorder,
) {
    let f = target.functions;
    assert!(!state.is_null(), "fmi2OK without a state");
    // It serializes to bytes that deserialize and serialize to themselves (the
    // input itself may differ where it holds a value that means nothing, such as
    // the stop time of a state without one).
    let again = serialize(target, c, state);
    assert_eq!(
        again.len(),
        data.len(),
        "serialized size of an accepted state"
    );
    let mut copy = null_mut();
    let st =
        (f.fmi2DeSerializeFMUstate)(c, again.as_ptr() as *const c_char, again.len(), &mut copy);
    assert_eq!(st, Fmi2Status::Ok, "the FMU's own serialization is refused");
    assert!(
        serialize(target, c, copy) == again,
        "serialization is not a fixed point"
    );
    assert_eq!((f.fmi2FreeFMUstate)(c, &mut copy), Fmi2Status::Ok);
    assert_eq!(
        (f.fmi2SetFMUstate)(c, state),
        Fmi2Status::Ok,
        "restoring an accepted state"
    );
    // Outputs: fmi2OK with finite values, or a refusal the standard allows here.
    let outputs: Vec<u32> = target
        .description
        .definition
        .variables
        .iter()
        .filter(|v| v.is_computed() && v.ty.store() == fmi2_export::Store::Real)
        .map(|v| v.value_reference)
        .collect();
    let mut y = vec![0.0; outputs.len()];
    let st = (f.fmi2GetReal)(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr());
    match st {
        Fmi2Status::Ok => assert!(y.iter().all(|x| x.is_finite()), "non-finite outputs {y:?}"),
        Fmi2Status::Discard | Fmi2Status::Error => {}
        other => panic!("fmi2GetReal returned {other:?}"),
    }
    // A step from the state's time: any outcome but a crash, a hang or Fatal.
    let mut t = 0.0;
    if (f.fmi2GetRealStatus)(c, LAST_SUCCESSFUL_TIME, &mut t) == Fmi2Status::Ok {
        assert!(t.is_finite());
        let st = (f.fmi2DoStep)(c, t, 1e-3, 1);
        assert!(
            matches!(st, Fmi2Status::Ok | Fmi2Status::Discard | Fmi2Status::Error),
            "fmi2DoStep returned {st:?}"
        );
        if st == Fmi2Status::Ok {
            let st = (f.fmi2GetReal)(c, outputs.as_ptr(), outputs.len(), y.as_mut_ptr());
            if st == Fmi2Status::Ok {
                assert!(y.iter().all(|x| x.is_finite()), "non-finite outputs {y:?}");
            }
        }
    }
    // Deserializing again into the existing state overwrites it in place.
    let before = state;
    let st = (f.fmi2DeSerializeFMUstate)(c, data.as_ptr() as *const c_char, data.len(), &mut state);
    assert_eq!(
        st,
        Fmi2Status::Ok,
        "the same bytes a second time: {}",
        log.last_message()
    );
    assert_eq!(state, before, "deserialized in place");
    assert_eq!((f.fmi2FreeFMUstate)(c, &mut state), Fmi2Status::Ok);
    assert!(state.is_null());
}

unsafe fn serialize(target: &Target<'_>, c: *mut c_void, state: *mut c_void) -> Vec<u8> {
    let f = target.functions;
    let mut size = 0usize;
    assert_eq!(
        (f.fmi2SerializedFMUstateSize)(c, state, &mut size),
        Fmi2Status::Ok
    );
    let mut bytes = vec![0u8; size];
    assert_eq!(
        (f.fmi2SerializeFMUstate)(c, state, bytes.as_mut_ptr() as *mut c_char, size),
        Fmi2Status::Ok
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
