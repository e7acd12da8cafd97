//! The study's command line and `--params` files.

use crate::Error;
use cosim::closed_loop::Parameters;
use std::path::PathBuf;

/// Command-line options of the study (see [`Options::parse`]).
#[derive(Clone, Debug)]
pub struct Options {
    /// Output folder.
    pub out: PathBuf,
    /// ω of the reference for every scenario (None: the controller's default π/5).
    pub omega: Option<f64>,
    /// δτ2 as the 75 % loss the text describes (`paper2Loss`) instead of as printed.
    pub loss: bool,
    /// Worker threads (None: the available parallelism).
    pub jobs: Option<usize>,
    /// Short runs (12 s) for tests.
    pub quick: bool,
    /// Applied to every scenario's plant, before the scenario's own selections.
    pub plant: Parameters,
    /// Applied to every scenario's controller, before the scenario's own selections.
    pub controller: Parameters,
    /// Report progress on stderr.
    pub progress: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            out: fmu_build::target_dir().join("study"),
            omega: None,
            loss: false,
            jobs: None,
            quick: false,
            plant: Vec::new(),
            controller: Vec::new(),
            progress: true,
        }
    }
}

/// The study's command line, parsed by clap ([`Options::parse`] turns it into
/// [`Options`]).
#[derive(clap::Parser, Debug)]
#[command(
    name = "study",
    about = "The paper's section V study through the packaged FMUs (Tables I and II, the claims, series and figures)"
)]
struct Cli {
    /// Output folder (default: target/study)
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Frequency of the reference for every scenario (rad/s; default pi/5)
    #[arg(long, value_name = "X", value_parser = positive_number)]
    omega: Option<f64>,
    /// Fault 2 as the 75 % loss of the text (paper2Loss) instead of as printed (paper2)
    #[arg(long)]
    loss: bool,
    /// Worker threads (default: the available cores)
    #[arg(long, value_name = "N", value_parser = at_least_one)]
    jobs: Option<usize>,
    /// 12 s runs instead of 30 s (for tests)
    #[arg(long)]
    quick: bool,
    /// Lines controller.NAME=VALUE or plant.NAME=VALUE, applied to every scenario (a
    /// scenario's own selections of controller, reaching, surface, velocity_source and
    /// fault_scenario take precedence; # starts a comment); may be repeated
    #[arg(long, value_name = "FILE")]
    params: Vec<PathBuf>,
}

/// Why a number of the command line is refused.
#[derive(Debug, thiserror::Error)]
enum NumberError {
    #[error(transparent)]
    Real(#[from] std::num::ParseFloatError),
    #[error(transparent)]
    Count(#[from] std::num::ParseIntError),
    #[error("must be a positive number")]
    NotPositive,
    #[error("must be at least 1")]
    Zero,
}

fn positive_number(text: &str) -> Result<f64, NumberError> {
    let x: f64 = text.parse()?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(NumberError::NotPositive)
    }
}

fn at_least_one(text: &str) -> Result<usize, NumberError> {
    match text.parse::<usize>()? {
        0 => Err(NumberError::Zero),
        n => Ok(n),
    }
}

/// The help text of the study's command line.
pub fn usage() -> String {
    <Cli as clap::CommandFactory>::command()
        .render_help()
        .to_string()
}

impl Options {
    /// Parses the command line (without the program name). `Ok(None)` for `--help`.
    pub fn parse(args: &[String]) -> Result<Option<Options>, Error> {
        use clap::error::ErrorKind;
        let argv = std::iter::once("study".to_string()).chain(args.iter().cloned());
        let cli = match <Cli as clap::Parser>::try_parse_from(argv) {
            Ok(cli) => cli,
            Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
                return Ok(None)
            }
            Err(e) => return Err(Error::Usage(e.to_string())),
        };
        let mut o = Options::default();
        if let Some(out) = cli.out {
            o.out = out;
        }
        o.omega = cli.omega;
        o.loss = cli.loss;
        o.jobs = cli.jobs;
        o.quick = cli.quick;
        for file in &cli.params {
            let text = std::fs::read_to_string(file).map_err(Error::io(file))?;
            let (plant, controller) = parse_params(&text)
                .map_err(|e| Error::Usage(format!("{}: {e}", file.display())))?;
            o.plant.extend(plant);
            o.controller.extend(controller);
        }
        Ok(Some(o))
    }

    /// Length of every run (s).
    pub fn stop_time(&self) -> f64 {
        if self.quick {
            12.0
        } else {
            30.0
        }
    }

    /// The controller parameters every scenario gets: the file's, then `--omega`.
    pub(crate) fn common_controller(&self) -> Parameters {
        let mut c = self.controller.clone();
        if let Some(w) = self.omega {
            c.push(("omega".into(), format!("{w}")));
        }
        c
    }
}

/// Parses a `--params` file: `controller.NAME=VALUE` and `plant.NAME=VALUE` lines;
/// blank lines and `#` comments are skipped. Returns (plant, controller).
pub fn parse_params(text: &str) -> Result<(Parameters, Parameters), Error> {
    let mut plant = Vec::new();
    let mut controller = Vec::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let bad = || {
            Error::Usage(format!(
                "line {}: expected controller.NAME=VALUE or plant.NAME=VALUE, got {raw:?}",
                n + 1
            ))
        };
        let (key, value) = line.split_once('=').ok_or_else(bad)?;
        let (which, name) = key.trim().split_once('.').ok_or_else(bad)?;
        let entry = (name.trim().to_string(), value.trim().to_string());
        if entry.0.is_empty() || entry.1.is_empty() {
            return Err(bad());
        }
        match which {
            "controller" => controller.push(entry),
            "plant" => plant.push(entry),
            _ => return Err(bad()),
        }
    }
    Ok((plant, controller))
}
