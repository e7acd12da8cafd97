//! The test of this crate (`tests/closed_loop.rs`) drives the packaged FMUs with the
//! `fmi` crate, an importer written independently of this project, and compares its
//! closed loop with the project's own master (`study`).
