//! Fault-injection campaigns through the packaged FMUs (`bash run-campaign.sh` wraps it).
//!
//! ```text
//! campaign run FILE [--out DIR] [--jobs N] [--resume] [--fmus DIR] [--quiet]
//! campaign check FILE [--fmus DIR]
//! campaign prepare FILE --out DIR [--resume]
//! campaign batch FILE|- --ids LIST [--fmus DIR]
//! campaign finish FILE --out DIR
//! ```
//!
//! `run` runs every scenario on local threads. A cluster driver (scripts/campaign_ray.py)
//! uses the other three: `prepare` opens the folder and prints the ids still to run,
//! every task runs `batch` on its ids (the campaign file on stdin with `-`) and gets
//! the CSV rows on stdout, and `finish` sorts the rows and writes the summary.

use campaign::output::{self, Store};
use campaign::run::{self, Fmus};
use campaign::spec::{Campaign, SpecError};
use std::io::{Read, Write};
use std::num::NonZeroUsize;
use std::path::PathBuf;
use std::process::ExitCode;

/// What to do with the campaign.
#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Command {
    /// Run every scenario on local threads.
    Run,
    /// Check the campaign's parameters against the FMUs.
    Check,
    /// Open the output folder and print the ids still to run.
    Prepare,
    /// Run the scenarios of --ids and print their CSV rows.
    Batch,
    /// Sort the rows and write the summary.
    Finish,
}

/// Fault-injection campaigns through the packaged FMUs.
#[derive(clap::Parser)]
#[command(
    name = "campaign",
    after_help = "DIR defaults to target/campaign/NAME; --fmus to the folder of the packaged \
                  Puma560.fmu and Aftc.fmu (target/fmu); --jobs to the available cores; LIST \
                  is ids and ranges (0-9,12)."
)]
struct Args {
    #[arg(value_enum)]
    command: Command,
    /// The campaign file (TOML, see campaigns/example.toml); `-` reads it from stdin.
    file: String,
    /// The output folder.
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// The folder of the packaged FMUs.
    #[arg(long, value_name = "DIR", default_value_os_t = fmu_build::fmu_dir())]
    fmus: PathBuf,
    /// Worker threads of `run`.
    #[arg(long, value_name = "N")]
    jobs: Option<NonZeroUsize>,
    /// Continue a folder that holds part of this campaign.
    #[arg(long)]
    resume: bool,
    /// No progress on stderr.
    #[arg(long)]
    quiet: bool,
    /// The scenarios of `batch`.
    #[arg(long, value_name = "LIST")]
    ids: Option<String>,
}

fn load(file: &str) -> Result<Campaign, SpecError> {
    if file == "-" {
        let mut text = String::new();
        std::io::stdin()
            .read_to_string(&mut text)
            .map_err(|source| SpecError::Read {
                origin: "stdin".into(),
                source,
            })?;
        Campaign::parse(&text, "campaign")
    } else {
        Campaign::load(std::path::Path::new(file))
    }
}

fn out_dir(a: &Args, c: &Campaign) -> PathBuf {
    a.out.clone().unwrap_or_else(|| {
        let safe: String = c
            .name
            .chars()
            .map(|ch| {
                if ch.is_ascii_alphanumeric() || "-_.".contains(ch) {
                    ch
                } else {
                    '_'
                }
            })
            .collect();
        fmu_build::target_dir().join("campaign").join(safe)
    })
}

/// The packaged FMUs, or what to do when they are missing.
fn load_fmus(a: &Args) -> Result<Fmus, Box<dyn std::error::Error>> {
    Fmus::load(&a.fmus).map_err(|e| {
        format!("{e} (build and package the FMUs first: cargo run --release -p fmu-build)").into()
    })
}

fn run() -> Result<ExitCode, Box<dyn std::error::Error>> {
    let a = <Args as clap::Parser>::parse();
    let c = load(&a.file)?;
    match a.command {
        Command::Check => {
            let fmus = load_fmus(&a)?;
            campaign::check_parameters(&fmus, &c)?;
            println!(
                "{}: {} scenarios of {} s, {} communication points each",
                c.name,
                c.scenarios.len(),
                c.duration,
                c.communication_points().len()
            );
        }
        Command::Run => {
            let fmus = load_fmus(&a)?;
            campaign::check_parameters(&fmus, &c)?;
            let out = out_dir(&a, &c);
            let jobs = a.jobs.map(NonZeroUsize::get).unwrap_or_else(|| {
                std::thread::available_parallelism()
                    .map(|n| n.get())
                    .unwrap_or(1)
            });
            run::catch_interrupts();
            if !a.quiet {
                eprintln!(
                    "campaign {}: {} scenarios of {} s on {jobs} thread(s) through Puma560.fmu and Aftc.fmu into {}",
                    c.name,
                    c.scenarios.len(),
                    c.duration,
                    out.display()
                );
            }
            let r = campaign::run_local(&fmus, &c, &out, jobs, a.resume, !a.quiet)?;
            if !r.complete {
                let (_, pending) = Store::open(&out, &c, true)?;
                eprintln!(
                    "interrupted: {} of {} scenarios are in {}; continue with --resume",
                    c.scenarios.len() - pending.len(),
                    c.scenarios.len(),
                    out.display()
                );
                return Ok(ExitCode::from(130));
            }
            if !a.quiet {
                eprintln!(
                    "{} scenarios in {:.1} s ({:.1} ms per scenario on {jobs} thread(s)); wrote scenarios.csv and summary.json",
                    r.ran,
                    r.elapsed.as_secs_f64(),
                    1e3 * r.elapsed.as_secs_f64() / r.ran.max(1) as f64
                );
            }
            if let Some(s) = &r.summary {
                print!("{}", output::summary_markdown(s));
            }
        }
        Command::Prepare => {
            let out = out_dir(&a, &c);
            let (_, pending) = Store::open(&out, &c, a.resume)?;
            let list: Vec<String> = pending.iter().map(|i| i.to_string()).collect();
            println!("{}", list.join(","));
        }
        Command::Batch => {
            let ids = campaign::parse_ids(
                a.ids.as_deref().ok_or("batch needs --ids")?,
                c.scenarios.len(),
            )?;
            let fmus = load_fmus(&a)?;
            let text = campaign::run_batch(&fmus, &c, &ids)?;
            let mut stdout = std::io::stdout().lock();
            stdout
                .write_all(text.as_bytes())
                .and_then(|_| stdout.flush())
                .map_err(|e| format!("stdout: {e}"))?;
        }
        Command::Finish => {
            let out = out_dir(&a, &c);
            let s = output::finish(&out, &c)?;
            print!("{}", output::summary_markdown(&s));
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn main() -> ExitCode {
    match run() {
        Ok(code) => code,
        Err(e) => {
            eprintln!("campaign: {e}");
            ExitCode::FAILURE
        }
    }
}
