//! `cargo run --release -p fmu-build` builds and packages every FMU into target/fmu/.
//!
//! Options:
//! - `--write-descriptions`: rewrite modelDescription/*.xml and modelDescription/fmi3/*.xml
//!   from the code (commit them);
//! - `--check-descriptions`: fail if they differ from the code;
//! - `--write-readme`: rewrite the README's parameter table from the Aftc model.
//!
//! The reference run of the plant without FMI is `cargo run -p cosim --bin reference-plant`.

use clap::Parser;
use fmu_build::BuildError;
use std::process::ExitCode;

/// Builds and packages Puma560.fmu, Aftc.fmu (FMI 2.0 and 3.0) and ClosedLoop.ssp into
/// target/fmu/ (after checking that modelDescription/ is up to date), or does one of the
/// chores.
#[derive(Parser)]
#[command(name = "fmu-build")]
struct Cli {
    /// Rewrite modelDescription/*.xml and modelDescription/fmi3/*.xml from the code (commit them)
    #[arg(long, group = "chore")]
    write_descriptions: bool,
    /// Fail if modelDescription/*.xml or modelDescription/fmi3/*.xml differ from the code
    #[arg(long, group = "chore")]
    check_descriptions: bool,
    /// Rewrite the parameter table of README.md from the Aftc model
    #[arg(long, group = "chore")]
    write_readme: bool,
}

fn check_descriptions() -> Result<(), BuildError> {
    for spec in fmu_build::ALL {
        fmu_build::check_committed_description(&spec)?;
    }
    for spec in fmu_build::fmi3::ALL {
        fmu_build::fmi3::check_committed_description(&spec)?;
    }
    Ok(())
}

fn run(cli: Cli) -> Result<(), BuildError> {
    if cli.write_descriptions {
        for spec in fmu_build::ALL {
            let path = fmu_build::write_committed_description(&spec)?;
            println!("wrote {}", path.display());
        }
        for spec in fmu_build::fmi3::ALL {
            let path = fmu_build::fmi3::write_committed_description(&spec)?;
            println!("wrote {}", path.display());
        }
    } else if cli.write_readme {
        let path = fmu_build::workspace_root().join("README.md");
        let readme = std::fs::read_to_string(&path).map_err(BuildError::io("README.md"))?;
        let updated =
            fmu_build::docs::readme_with_parameters(&readme, &fmu_build::AFTC.description())?;
        std::fs::write(&path, updated).map_err(BuildError::io("README.md"))?;
        println!("updated the parameter table of README.md");
    } else if cli.check_descriptions {
        check_descriptions()?;
        println!("modelDescription/ is up to date");
    } else {
        check_descriptions()?;
        for path in fmu_build::build_all()? {
            let size = std::fs::metadata(&path).map(|m| m.len()).unwrap_or(0);
            println!("packaged {} ({} kB)", path.display(), size / 1024);
        }
        // Said again after the build's output, where it cannot scroll away.
        if let Some(warning) = fmu_build::toolchain::Toolchain::detect().warning() {
            eprintln!("fmu-build: {warning}");
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}
