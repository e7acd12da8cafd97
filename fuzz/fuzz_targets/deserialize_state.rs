//! The input is a serialized FMU state, given to both FMUs' fmi2DeSerializeFMUstate
//! (`conformance::fuzzing::deserialize_state` says what is checked).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for t in conformance::inprocess::targets() {
        let _ = conformance::fuzzing::deserialize_state(t, data);
    }
});
