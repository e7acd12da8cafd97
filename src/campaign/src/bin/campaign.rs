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
use std::path::PathBuf;
use std::process::ExitCode;

const USAGE: &str = "usage:
  campaign run FILE [--out DIR] [--jobs N] [--resume] [--fmus DIR] [--quiet]
  campaign check FILE [--fmus DIR]
  campaign prepare FILE --out DIR [--resume]
  campaign batch FILE|- --ids LIST [--fmus DIR]
  campaign finish FILE --out DIR
FILE is a campaign file (TOML, see campaigns/example.toml); DIR defaults to
target/campaign/NAME; --fmus to the folder of the packaged Puma560.fmu and Aftc.fmu
(target/fmu); --jobs to the available cores; LIST is ids and ranges (0-9,12).";

struct Args {
    command: String,
    file: String,
    out: Option<PathBuf>,
    fmus: PathBuf,
    jobs: Option<usize>,
    resume: bool,
    quiet: bool,
    ids: Option<String>,
}

fn parse_args(args: &[String]) -> Result<Option<Args>, String> {
    if args.is_empty() || args.iter().any(|a| a == "--help" || a == "-h") {
        return Ok(None);
    }
    let mut a = Args {
        command: args[0].clone(),
        file: String::new(),
        out: None,
        fmus: fmu_build::fmu_dir(),
        jobs: None,
        resume: false,
        quiet: false,
        ids: None,
    };
    let mut it = args[1..].iter();
    while let Some(arg) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))
        };
        match arg.as_str() {
            "--out" => a.out = Some(PathBuf::from(value("--out")?)),
            "--fmus" => a.fmus = PathBuf::from(value("--fmus")?),
            "--ids" => a.ids = Some(value("--ids")?),
            "--jobs" => {
                let v = value("--jobs")?;
                let n: usize = v.parse().map_err(|e| format!("--jobs {v}: {e}"))?;
                if n == 0 {
                    return Err("--jobs must be at least 1".into());
                }
                a.jobs = Some(n);
            }
            "--resume" => a.resume = true,
            "--quiet" => a.quiet = true,
            x if x.starts_with("--") => return Err(format!("unknown option {x}\n{USAGE}")),
            x if a.file.is_empty() => a.file = x.to_string(),
            x => return Err(format!("unexpected argument {x}\n{USAGE}")),
        }
    }
    if a.file.is_empty() {
        return Err(format!("no campaign file\n{USAGE}"));
    }
    Ok(Some(a))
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

fn load_fmus(a: &Args) -> Result<Fmus, String> {
    Fmus::load(&a.fmus).map_err(|e| {
        format!("{e} (build and package the FMUs first: cargo run --release -p fmu-build)")
    })
}

fn run() -> Result<ExitCode, Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some(a) = parse_args(&args)? else {
        println!("{USAGE}");
        return Ok(ExitCode::SUCCESS);
    };
    let c = load(&a.file)?;
    match a.command.as_str() {
        "check" => {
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
        "run" => {
            let fmus = load_fmus(&a)?;
            campaign::check_parameters(&fmus, &c)?;
            let out = out_dir(&a, &c);
            let jobs = a.jobs.unwrap_or_else(|| {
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
        "prepare" => {
            let out = out_dir(&a, &c);
            let (_, pending) = Store::open(&out, &c, a.resume)?;
            let list: Vec<String> = pending.iter().map(|i| i.to_string()).collect();
            println!("{}", list.join(","));
        }
        "batch" => {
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
        "finish" => {
            let out = out_dir(&a, &c);
            let s = output::finish(&out, &c)?;
            print!("{}", output::summary_markdown(&s));
        }
        other => return Err(format!("unknown command {other}\n{USAGE}").into()),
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
