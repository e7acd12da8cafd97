//! The input bytes are the choices of the adversarial driver (which function, which
//! arguments), for both FMUs (`conformance::fuzzing::call_sequence`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for t in conformance::inprocess::targets() {
        conformance::fuzzing::call_sequence(t, data);
    }
});
