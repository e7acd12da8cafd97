//! Fault-injection campaigns: a TOML file of fault grids ([`spec`]) expanded into
//! thousands of closed-loop scenarios, each run through the packaged `Puma560.fmu`
//! and `Aftc.fmu` by the project's own master ([`run`]), on all local cores or in
//! batches on a cluster (the `campaign batch` command a cluster task calls), with the
//! results and their summary in a folder that an interrupted campaign resumes from
//! ([`output`]).

mod error;
pub mod output;
pub mod run;
pub mod spec;

pub use error::Error;
use output::{Row, Store};
use run::Fmus;
use spec::Campaign;
use std::io::{IsTerminal, Write};
use std::path::Path;
use std::time::{Duration, Instant};

/// A progress display on stderr: scenarios done, rate, time left. On a terminal a
/// bar redrawn in place; elsewhere (CI logs) a line every 10 %.
pub struct Progress {
    total: usize,
    done: usize,
    start_done: usize,
    started: Instant,
    tty: bool,
    last_draw: Instant,
    last_decile: usize,
}

fn clock(d: Duration) -> String {
    let s = d.as_secs();
    format!("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
}

impl Progress {
    /// `done` of `total` scenarios already finished (a resumed campaign).
    pub fn new(total: usize, done: usize) -> Progress {
        Progress {
            total,
            done,
            start_done: done,
            started: Instant::now(),
            tty: std::io::stderr().is_terminal(),
            last_draw: Instant::now() - Duration::from_secs(1),
            last_decile: done * 10 / total.max(1),
        }
    }
    pub fn add(&mut self, n: usize) {
        self.done += n;
    }
    fn line(&self) -> String {
        let elapsed = self.started.elapsed().as_secs_f64();
        let new = self.done - self.start_done;
        let rate = if elapsed > 0.0 {
            new as f64 / elapsed
        } else {
            0.0
        };
        let left = if rate > 0.0 {
            clock(Duration::from_secs_f64(
                (self.total - self.done) as f64 / rate,
            ))
        } else {
            "?".into()
        };
        let width = 30;
        let filled = self.done * width / self.total.max(1);
        format!(
            "[{}{}] {}/{} scenarios  {:.1}/s  {} left",
            "#".repeat(filled),
            ".".repeat(width - filled),
            self.done,
            self.total,
            rate,
            left
        )
    }
    /// Redraws when due.
    pub fn draw(&mut self) {
        let mut err = std::io::stderr();
        if self.tty {
            if self.last_draw.elapsed() >= Duration::from_millis(100) || self.done == self.total {
                let _ = write!(err, "\r{}\x1b[K", self.line());
                self.last_draw = Instant::now();
            }
        } else {
            let decile = self.done * 10 / self.total.max(1);
            if decile > self.last_decile {
                let _ = writeln!(err, "{}", self.line());
                self.last_decile = decile;
            }
        }
    }
    /// Ends the display (a final newline on a terminal).
    pub fn finish(&mut self) {
        self.last_draw = Instant::now() - Duration::from_secs(1);
        self.draw();
        if self.tty {
            let _ = writeln!(std::io::stderr());
        }
    }
}

/// How a local run ended.
#[derive(Debug)]
pub struct LocalRun {
    /// Rows computed in this run (not counting those a resume found).
    pub ran: usize,
    pub elapsed: Duration,
    /// All scenarios have rows (the folder has its sorted CSV and summary).
    pub complete: bool,
    pub summary: Option<serde_json::Value>,
}

/// Runs `campaign` into `out` on `jobs` threads, from what `out` holds when `resume`.
/// An interrupt ([`run::catch_interrupts`]) stops it with the folder consistent.
pub fn run_local(
    fmus: &Fmus,
    campaign: &Campaign,
    out: &Path,
    jobs: usize,
    resume: bool,
    progress: bool,
) -> Result<LocalRun, Error> {
    let (mut store, pending) = Store::open(out, campaign, resume)?;
    let total = campaign.scenarios.len();
    let mut bar = Progress::new(total, total - pending.len());
    let started = Instant::now();
    let ran = run::run_parallel(fmus, campaign, &pending, jobs, |row: Option<Row>| {
        if let Some(row) = row {
            store.append(std::slice::from_ref(&row))?;
            bar.add(1);
        }
        if progress {
            bar.draw();
        }
        Ok(())
    })?;
    if progress {
        bar.finish();
    }
    let elapsed = started.elapsed();
    let complete = ran == pending.len();
    let summary = if complete {
        Some(output::finish(out, campaign)?)
    } else {
        None
    };
    Ok(LocalRun {
        ran,
        elapsed,
        complete,
        summary,
    })
}

/// Parses a list of ids: `3,5,7-12`.
pub fn parse_ids(text: &str, n: usize) -> Result<Vec<usize>, Error> {
    let mut ids = Vec::new();
    for part in text.split(',').filter(|p| !p.is_empty()) {
        let (a, b) = match part.split_once('-') {
            Some((a, b)) => (a, b),
            None => (part, part),
        };
        let parse = |x: &str| {
            x.trim().parse::<usize>().map_err(|e| Error::Ids {
                part: part.to_string(),
                what: e.to_string(),
            })
        };
        let (a, b) = (parse(a)?, parse(b)?);
        if a > b || b >= n {
            return Err(Error::Ids {
                part: part.to_string(),
                what: format!(
                    "not a range of scenario ids (the campaign has 0..{})",
                    n.saturating_sub(1)
                ),
            });
        }
        ids.extend(a..=b);
    }
    Ok(ids)
}

/// Runs `ids` one after another (a cluster task's batch) and returns their CSV lines.
pub fn run_batch(fmus: &Fmus, campaign: &Campaign, ids: &[usize]) -> Result<String, Error> {
    let points = campaign.communication_points();
    let mut text = String::new();
    for &id in ids {
        let s = &campaign.scenarios[id];
        let o = run::run_scenario_on(fmus, campaign, s, &points)?;
        text.push_str(&Row::new(s, &o).csv_line());
    }
    Ok(text)
}

/// Checks the campaign's `[controller]` and `[plant]` tables against the FMUs: every
/// name is a parameter of that model and its value is accepted, so that a campaign
/// with a wrong table stops before its first scenario, naming the key and line.
pub fn check_parameters(fmus: &Fmus, campaign: &Campaign) -> Result<(), Error> {
    for (table, fmu, params) in [
        ("controller", &fmus.controller, &campaign.controller),
        ("plant", &fmus.plant, &campaign.plant),
    ] {
        for p in params {
            let at = |what: String| {
                Error::Spec(spec::SpecError::Key {
                    origin: campaign.origin.clone(),
                    line: p.line,
                    key: format!("{table}.{}", p.name),
                    what,
                })
            };
            let info = fmu.info.variable(&p.name).map_err(|_| {
                at(format!(
                    "{} has no variable of that name",
                    fmu.info.model_identifier
                ))
            })?;
            if info.causality != "parameter" {
                return Err(at(format!(
                    "a {} of {}, not a parameter",
                    info.causality, fmu.info.model_identifier
                )));
            }
            let mut inst = fmu.instantiate("check", false)?;
            inst.set_by_name(&p.name, &p.value)
                .map_err(|e| at(e.to_string()))?;
        }
    }
    // Values that pass alone but not together (l/p, phi) are refused at initialization.
    if let Some(s) = campaign.scenarios.first() {
        let mut one = campaign.clone();
        one.duration = one.steps[0];
        run::run_scenario(fmus, &one, s).map_err(|e| Error::Tables {
            origin: campaign.origin.clone(),
            source: Box::new(e),
        })?;
    }
    Ok(())
}
