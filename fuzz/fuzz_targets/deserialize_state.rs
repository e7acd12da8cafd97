//! The input is a serialized FMU state, given to both FMUs' fmi2DeSerializeFMUstate
//! (`fmu_build::fuzzing::deserialize_state` says what is checked).
#![no_main]

use libfuzzer_sys::fuzz_target;

mod targets;

fuzz_target!(|data: &[u8]| {
    for t in targets::targets() {
        let _ = fmu_build::fuzzing::deserialize_state(t, data);
    }
});
