//! Compiles the C reference kernels (c/puma560.c) with the C compiler cargo finds,
//! at the optimization level of the profile (-O3 for `cargo bench`).
fn main() {
    println!("cargo:rerun-if-changed=c/puma560.c");
    cc::Build::new()
        .file("c/puma560.c")
        .warnings(true)
        .compile("puma560_c");
}
