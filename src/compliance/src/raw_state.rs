//! The FMU-state functions of FMI 2.0 called on raw pointers, past the checks of
//! `fmi2_host::Instance` (which refuses another instance's state before calling the
//! FMU): for the tests of what the FMU itself refuses. Each call that must succeed
//! asserts fmi2OK with what the FMU logged.

// The pointers go to the FMU as they are, on purpose: checking them (another
// instance's state, a freed one) is the FMU's part, and what the tests test.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use fmi2_host::Instance;
use fmi2_sys::Fmi2Status;
use std::ffi::{c_char, c_void};
use std::ptr::null_mut;

/// fmi2GetFMUstate into a fresh pointer.
pub fn get_state(inst: &Instance<'_>) -> *mut c_void {
    let mut s = null_mut();
    // SAFETY: a live component and a pointer to a local.
    let st = unsafe { (inst.f().fmi2GetFMUstate)(inst.component, &mut s) };
    assert_eq!(st, Fmi2Status::Ok, "{:?}", inst.log.messages());
    assert!(!s.is_null());
    s
}

/// fmi2SetFMUstate of `s`, which must succeed.
pub fn set_state(inst: &Instance<'_>, s: *mut c_void) {
    // SAFETY: a live component; the FMU checks the state pointer itself.
    let st = unsafe { (inst.f().fmi2SetFMUstate)(inst.component, s) };
    assert_eq!(st, Fmi2Status::Ok, "{:?}", inst.log.messages());
}

/// fmi2FreeFMUstate of `s`, which must succeed and set the pointer to NULL.
pub fn free_state(inst: &Instance<'_>, mut s: *mut c_void) {
    // SAFETY: a live component and a pointer to a local; the FMU checks the state.
    let st = unsafe { (inst.f().fmi2FreeFMUstate)(inst.component, &mut s) };
    assert_eq!(st, Fmi2Status::Ok, "{:?}", inst.log.messages());
    assert!(s.is_null(), "fmi2FreeFMUstate sets the pointer to NULL");
}

/// The bytes of `s` (fmi2SerializedFMUstateSize, then fmi2SerializeFMUstate).
pub fn serialize(inst: &Instance<'_>, s: *mut c_void) -> Vec<u8> {
    let f = inst.f();
    let mut size = 0usize;
    // SAFETY: a live component and a pointer to a local; the FMU checks the state.
    let st = unsafe { (f.fmi2SerializedFMUstateSize)(inst.component, s, &mut size) };
    assert_eq!(st, Fmi2Status::Ok, "{:?}", inst.log.messages());
    let mut bytes = vec![0u8; size];
    // SAFETY: `bytes` holds `size` bytes.
    let st = unsafe {
        (f.fmi2SerializeFMUstate)(inst.component, s, bytes.as_mut_ptr() as *mut c_char, size)
    };
    assert_eq!(st, Fmi2Status::Ok, "{:?}", inst.log.messages());
    bytes
}

/// fmi2DeSerializeFMUstate into a new state: the status and the state.
pub fn deserialize(inst: &Instance<'_>, bytes: &[u8]) -> (Fmi2Status, *mut c_void) {
    deserialize_into(inst, bytes, null_mut())
}

/// fmi2DeSerializeFMUstate into `s` (null: a new state): the status and the state.
pub fn deserialize_into(
    inst: &Instance<'_>,
    bytes: &[u8],
    mut s: *mut c_void,
) -> (Fmi2Status, *mut c_void) {
    // SAFETY: a live component, `bytes` readable for its length, a pointer to a
    // local; the FMU checks the bytes and the state.
    let st = unsafe {
        (inst.f().fmi2DeSerializeFMUstate)(
            inst.component,
            bytes.as_ptr() as *const c_char,
            bytes.len(),
            &mut s,
        )
    };
    (st, s)
}
