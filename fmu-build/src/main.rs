//! `cargo run --release -p fmu-build` builds and packages every FMU into target/fmu/.
//!
//! Options:
//! - `--write-descriptions`: rewrite modelDescription/*.xml from the code (commit them);
//! - `--check-descriptions`: fail if modelDescription/*.xml differ from the code;
//! - `--write-readme`: rewrite the README's parameter table from the Aftc model.
//!
//! The reference run of the plant without FMI is `cargo run -p study --bin reference-plant`.

use std::process::ExitCode;

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("--write-descriptions") => {
            for spec in fmu_build::ALL {
                let path = fmu_build::write_committed_description(&spec)?;
                println!("wrote {}", path.display());
            }
            Ok(())
        }
        Some("--write-readme") => {
            let path = fmu_build::workspace_root().join("README.md");
            let readme = std::fs::read_to_string(&path).map_err(|e| format!("README.md: {e}"))?;
            let updated =
                fmu_build::docs::readme_with_parameters(&readme, &fmu_build::AFTC.description())?;
            std::fs::write(&path, updated).map_err(|e| format!("README.md: {e}"))?;
            println!("updated the parameter table of README.md");
            Ok(())
        }
        Some("--check-descriptions") => {
            for spec in fmu_build::ALL {
                fmu_build::check_committed_description(&spec)?;
            }
            println!("modelDescription/ is up to date");
            Ok(())
        }
        None => {
            for spec in fmu_build::ALL {
                fmu_build::check_committed_description(&spec)?;
            }
            for path in fmu_build::build_all()? {
                let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
                println!("packaged {} ({} kB)", path.display(), size / 1024);
            }
            Ok(())
        }
        Some(other) => Err(format!(
            "unknown option {other}; use no option, --write-descriptions, --check-descriptions or --write-readme"
        )),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}
