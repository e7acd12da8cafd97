//! `cargo run --release -p fmu-build` builds and packages every FMU into target/fmu/.
//!
//! Options:
//! - `--write-descriptions`: rewrite modelDescription/*.xml from the code (commit them);
//! - `--check-descriptions`: fail if modelDescription/*.xml differ from the code.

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
            "unknown option {other}; use no option, --write-descriptions or --check-descriptions"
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
