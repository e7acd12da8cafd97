//! The input bytes are the choices of the adversarial driver (which function, which
//! arguments), for both FMUs (`fmu_build::fuzzing::call_sequence`).
#![no_main]

use libfuzzer_sys::fuzz_target;

mod targets;

fuzz_target!(|data: &[u8]| {
    for t in targets::targets() {
        fmu_build::fuzzing::call_sequence(t, data);
    }
});
