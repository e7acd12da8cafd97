//! Puma560.fmu driven through its C ABI, as an importer sees it (`cargo test -p
//! puma560-fmu --test abi`): the packaged archive is unzipped, its binary dlopened
//! and every call goes through the exported `fmi2*` symbols ([`fmi2_host`]).
//!
//! What the FMU computes is compared with the physics crate's own
//! `puma560::Plant::step`, which is the same code: the results agree to the bit in
//! practice, and are asserted to agree within 1e-12 (relative to max(1, |x|)) so
//! that a different libm inlining in the test's debug build cannot break them.
//! Results of the same binary (state restore, instances side by side) must be
//! bit-identical.

mod common;

mod archive;
mod bad_calls;
mod fmu_state;
mod instantiate;
mod legal_runs;
mod status;
