//! Builds and packages the benchmark fixtures TrivialPlant.fmu and
//! TrivialController.fmu into target/fmu/fixtures/ (see `fmu_build::fixtures`):
//!
//! ```text
//! cargo run --release -p fmu-build --bin package-fixtures
//! ```

use std::process::ExitCode;

fn main() -> ExitCode {
    match fmu_build::fixtures::build_fixtures() {
        Ok(paths) => {
            for path in paths {
                let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
                println!("packaged {} ({} kB)", path.display(), size / 1024);
            }
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("package-fixtures: {e}");
            ExitCode::FAILURE
        }
    }
}
