//! What a campaign writes into its folder, and how a resumed one reads it back.
//!
//! - `campaign.toml`: the campaign file's text (a resume must be the same campaign);
//! - `scenarios.csv`: one row per finished scenario, appended whole lines at a time
//!   while the campaign runs (in completion order; a torn last line after a crash is
//!   dropped on resume) and sorted by id, through a rename, when it is complete;
//! - `summary.json`: the rates and distributions over the rows (written through a
//!   rename, from the sorted file).

use crate::run::Outcome;
use crate::spec::{Campaign, Scenario};
use crate::Error;
use serde_json::{json, Map, Value};
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The columns of `scenarios.csv`, in order.
pub const COLUMNS: [&str; 17] = [
    "id",
    "kind",
    "joint",
    "value",
    "time",
    "rate",
    "diverged",
    "first_detection_1",
    "first_detection_2",
    "first_detection_3",
    "delay_ms",
    "detected",
    "isolated",
    "false_alarm",
    "rmse_1",
    "rmse_2",
    "rmse_3",
];

/// One row of `scenarios.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct Row {
    pub id: usize,
    /// `bias`, `gain` or `none`.
    pub kind: String,
    pub joint: Option<usize>,
    pub value: Option<f64>,
    pub time: Option<f64>,
    pub rate: Option<f64>,
    /// t of the step the FMUs refused.
    pub diverged: Option<f64>,
    /// s; at or after the onset (healthy runs: at all).
    pub first_detection: [Option<f64>; 3],
    /// First detection of the faulty joint minus the onset, ms.
    pub delay_ms: Option<f64>,
    /// The faulty joint flagged at or after the onset (faulty runs only).
    pub detected: Option<bool>,
    /// Detected, and no other joint flagged at or after the onset (faulty runs only).
    pub isolated: Option<bool>,
    /// A flag before the onset, or any flag in a healthy run.
    pub false_alarm: bool,
    /// RMSE of the tracking error per link over the run (rad).
    pub rmse: [f64; 3],
}

/// Communication times are sums of steps: rounded to the nanosecond for the file.
fn ns(t: f64) -> f64 {
    (t * 1e9).round() / 1e9
}

impl Row {
    pub fn new(s: &Scenario, o: &Outcome) -> Row {
        let rmse = o
            .error_squares
            .map(|e| (e / o.samples.max(1) as f64).sqrt());
        let first_detection = o.first_detection.map(|t| t.map(ns));
        match &s.fault {
            None => Row {
                id: s.id,
                kind: "none".into(),
                joint: None,
                value: None,
                time: None,
                rate: None,
                diverged: o.diverged.map(ns),
                first_detection,
                delay_ms: None,
                detected: None,
                isolated: None,
                false_alarm: o.flag_before_onset || first_detection.iter().any(Option::is_some),
                rmse,
            },
            Some(f) => {
                let j = f.joint - 1;
                let detected = first_detection[j].is_some();
                let others = (0..3)
                    .filter(|&i| i != j)
                    .any(|i| first_detection[i].is_some());
                Row {
                    id: s.id,
                    kind: f.kind.name().into(),
                    joint: Some(f.joint),
                    value: Some(f.value),
                    time: Some(f.time),
                    rate: f.rate,
                    diverged: o.diverged.map(ns),
                    first_detection,
                    delay_ms: first_detection[j].map(|t| ((t - f.time) * 1e9).round() / 1e6),
                    detected: Some(detected),
                    isolated: Some(detected && !others),
                    false_alarm: o.flag_before_onset,
                    rmse,
                }
            }
        }
    }

    /// The CSV line (with its newline). Numbers in Rust's shortest round-trip form.
    pub fn csv_line(&self) -> String {
        fn num(x: Option<f64>) -> String {
            x.map(|v| format!("{v:?}")).unwrap_or_default()
        }
        fn flag(x: Option<bool>) -> String {
            x.map(|b| b.to_string()).unwrap_or_default()
        }
        let fields = [
            self.id.to_string(),
            self.kind.clone(),
            self.joint.map(|j| j.to_string()).unwrap_or_default(),
            num(self.value),
            num(self.time),
            num(self.rate),
            num(self.diverged),
            num(self.first_detection[0]),
            num(self.first_detection[1]),
            num(self.first_detection[2]),
            num(self.delay_ms),
            flag(self.detected),
            flag(self.isolated),
            self.false_alarm.to_string(),
            format!("{:e}", self.rmse[0]),
            format!("{:e}", self.rmse[1]),
            format!("{:e}", self.rmse[2]),
        ];
        let mut line = fields.join(",");
        line.push('\n');
        line
    }

    /// Reads a CSV line back (without its newline).
    pub fn parse(line: &str) -> Result<Row, RowError> {
        let f: Vec<&str> = line.split(',').collect();
        if f.len() != COLUMNS.len() {
            return Err(RowError::FieldCount {
                found: f.len(),
                expected: COLUMNS.len(),
            });
        }
        let refused = |i: usize, reason: &dyn std::fmt::Display| RowError::Value {
            column: COLUMNS[i],
            text: f[i].to_string(),
            reason: reason.to_string(),
        };
        let num = |i: usize| -> Result<Option<f64>, RowError> {
            if f[i].is_empty() {
                Ok(None)
            } else {
                f[i].parse::<f64>().map(Some).map_err(|e| refused(i, &e))
            }
        };
        let flag = |i: usize| -> Result<Option<bool>, RowError> {
            match f[i] {
                "" => Ok(None),
                "true" => Ok(Some(true)),
                "false" => Ok(Some(false)),
                _ => Err(refused(i, &"not true/false")),
            }
        };
        let required = |x: Option<f64>, i: usize| x.ok_or(RowError::Empty(COLUMNS[i]));
        Ok(Row {
            id: f[0].parse().map_err(|e| refused(0, &e))?,
            kind: match f[1] {
                k @ ("bias" | "gain" | "none") => k.to_string(),
                _ => return Err(refused(1, &"not bias, gain or none")),
            },
            joint: if f[2].is_empty() {
                None
            } else {
                Some(f[2].parse().map_err(|e| refused(2, &e))?)
            },
            value: num(3)?,
            time: num(4)?,
            rate: num(5)?,
            diverged: num(6)?,
            first_detection: [num(7)?, num(8)?, num(9)?],
            delay_ms: num(10)?,
            detected: flag(11)?,
            isolated: flag(12)?,
            false_alarm: flag(13)?.ok_or(RowError::Empty(COLUMNS[13]))?,
            rmse: [
                required(num(14)?, 14)?,
                required(num(15)?, 15)?,
                required(num(16)?, 16)?,
            ],
        })
    }
}

/// Why a line of a folder's scenarios.csv was refused.
#[derive(Debug, PartialEq, thiserror::Error)]
pub enum RowError {
    /// Not one field per column.
    #[error("{found} fields instead of {expected}")]
    FieldCount { found: usize, expected: usize },
    /// A field that does not read as its column's type.
    #[error("{column}: {text:?}: {reason}")]
    Value {
        column: &'static str,
        text: String,
        reason: String,
    },
    /// An empty field of a column that always has a value.
    #[error("{0} is empty")]
    Empty(&'static str),
    /// A scenario id the campaign does not have, or a second line for one.
    #[error("scenario {0} is not in the campaign or appears twice")]
    Scenario(usize),
}

fn header() -> String {
    let mut h = COLUMNS.join(",");
    h.push('\n');
    h
}

/// Writes `path` through a temporary file and a rename: a reader (or a crash) sees
/// the old file or the new one, never half of one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let tmp = path.with_extension(format!("partial.{}", std::process::id()));
    let mut f = File::create(&tmp).map_err(Error::io(&tmp))?;
    f.write_all(bytes)
        .and_then(|_| f.sync_all())
        .map_err(Error::io(&tmp))?;
    std::fs::rename(&tmp, path).map_err(Error::io(&path))
}

/// A campaign's folder, open for appending rows.
pub struct Store {
    pub dir: PathBuf,
    csv: File,
}

/// The rows a folder's `scenarios.csv` holds, with the length of its complete lines.
fn read_rows(path: &Path, n: usize) -> Result<(Vec<Row>, u64), Error> {
    let text = std::fs::read_to_string(path).map_err(Error::io(&path))?;
    // Only whole lines count: an interrupted append leaves at most a torn last line.
    let complete = text.rfind('\n').map_or(0, |i| i + 1);
    let mut lines = text[..complete].lines();
    if lines.next() != Some(header().trim_end()) {
        return Err(Error::Folder(format!(
            "{}: not a campaign's scenarios.csv (its first line is not the header)",
            path.display()
        )));
    }
    let mut seen = vec![false; n];
    let mut rows = Vec::new();
    for (k, line) in lines.enumerate() {
        let at = |source: RowError| Error::Csv {
            path: path.to_path_buf(),
            line: k + 2,
            source,
        };
        let row = Row::parse(line).map_err(at)?;
        if row.id >= n || seen[row.id] {
            return Err(at(RowError::Scenario(row.id)));
        }
        seen[row.id] = true;
        rows.push(row);
    }
    Ok((rows, complete as u64))
}

impl Store {
    /// Opens (or creates) `dir` for `campaign` and returns the ids still to run.
    /// Without `resume` the folder must not hold a campaign yet; with it, it must hold
    /// this one (the same file text), or nothing.
    pub fn open(
        dir: &Path,
        campaign: &Campaign,
        resume: bool,
    ) -> Result<(Store, Vec<usize>), Error> {
        std::fs::create_dir_all(dir).map_err(Error::io(&dir))?;
        let toml_path = dir.join("campaign.toml");
        let csv_path = dir.join("scenarios.csv");
        let n = campaign.scenarios.len();
        let existing = std::fs::read_to_string(&toml_path).ok();
        match (&existing, resume) {
            (Some(_), false) => {
                return Err(Error::Folder(format!(
                    "{} already holds a campaign: pass --resume to continue it, or choose another --out",
                    dir.display()
                )))
            }
            (Some(text), true) if *text != campaign.source => {
                return Err(Error::Folder(format!(
                    "{} holds another campaign (its campaign.toml differs from {}): cannot resume it with this file",
                    dir.display(),
                    campaign.origin
                )))
            }
            _ => {}
        }
        if existing.is_none() {
            // A folder without campaign.toml holds no results of ours.
            let _ = std::fs::remove_file(&csv_path);
            let _ = std::fs::remove_file(dir.join("summary.json"));
            write_atomic(&csv_path, header().as_bytes())?;
            write_atomic(&toml_path, campaign.source.as_bytes())?;
        }
        let (rows, complete) = if csv_path.exists() {
            read_rows(&csv_path, n)?
        } else {
            write_atomic(&csv_path, header().as_bytes())?;
            (Vec::new(), header().len() as u64)
        };
        let csv = OpenOptions::new()
            .write(true)
            .open(&csv_path)
            .map_err(Error::io(&csv_path))?;
        // Drop a torn last line, then append after the complete ones.
        csv.set_len(complete).map_err(Error::io(&csv_path))?;
        drop(csv);
        let csv = OpenOptions::new()
            .append(true)
            .open(&csv_path)
            .map_err(Error::io(&csv_path))?;
        let mut done = vec![false; n];
        for r in &rows {
            done[r.id] = true;
        }
        let pending = (0..n).filter(|&i| !done[i]).collect();
        Ok((
            Store {
                dir: dir.to_path_buf(),
                csv,
            },
            pending,
        ))
    }

    /// Appends rows, each line whole, in one write.
    pub fn append(&mut self, rows: &[Row]) -> Result<(), Error> {
        let text: String = rows.iter().map(Row::csv_line).collect();
        self.append_lines(&text)
    }

    /// Appends CSV lines (each ending with a newline) in one write.
    pub fn append_lines(&mut self, text: &str) -> Result<(), Error> {
        self.csv
            .write_all(text.as_bytes())
            .map_err(Error::io(self.dir.join("scenarios.csv")))
    }
}

/// When every scenario has its row: sorts `scenarios.csv` by id and writes
/// `summary.json`. Returns the summary.
pub fn finish(dir: &Path, campaign: &Campaign) -> Result<Value, Error> {
    let csv_path = dir.join("scenarios.csv");
    let n = campaign.scenarios.len();
    let (mut rows, _) = read_rows(&csv_path, n)?;
    if rows.len() != n {
        return Err(Error::Folder(format!(
            "{}: {} of {n} scenarios done; run again with --resume",
            csv_path.display(),
            rows.len()
        )));
    }
    rows.sort_by_key(|r| r.id);
    let mut text = header();
    for r in &rows {
        text.push_str(&r.csv_line());
    }
    write_atomic(&csv_path, text.as_bytes())?;
    let s = summary(&campaign.name, &rows);
    let mut json = serde_json::to_string_pretty(&s).expect("a JSON value serializes");
    json.push('\n');
    write_atomic(&dir.join("summary.json"), json.as_bytes())?;
    Ok(s)
}

/// Nearest-rank percentile of sorted values.
fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    let rank = ((p / 100.0) * sorted.len() as f64).ceil().max(1.0) as usize;
    Some(sorted[rank.min(sorted.len()) - 1])
}

fn rate(k: usize, n: usize) -> Value {
    if n == 0 {
        Value::Null
    } else {
        json!(k as f64 / n as f64)
    }
}

/// The rates and distributions over `rows`.
pub fn stats(rows: &[&Row]) -> Value {
    let faulty: Vec<&&Row> = rows.iter().filter(|r| r.kind != "none").collect();
    let detected = faulty.iter().filter(|r| r.detected == Some(true)).count();
    let isolated = faulty.iter().filter(|r| r.isolated == Some(true)).count();
    let false_alarms = rows.iter().filter(|r| r.false_alarm).count();
    let diverged = rows.iter().filter(|r| r.diverged.is_some()).count();
    let mut delays: Vec<f64> = faulty.iter().filter_map(|r| r.delay_ms).collect();
    delays.sort_by(f64::total_cmp);
    let rmse_max = rows
        .iter()
        .filter(|r| r.diverged.is_none())
        .flat_map(|r| r.rmse)
        .fold(None, |m: Option<f64>, x| Some(m.map_or(x, |m| m.max(x))));
    json!({
        "scenarios": rows.len(),
        "faulty": faulty.len(),
        "healthy": rows.len() - faulty.len(),
        "diverged": diverged,
        "detection_rate": rate(detected, faulty.len()),
        "isolation_rate": rate(isolated, faulty.len()),
        "false_alarm_rate": rate(false_alarms, rows.len()),
        "delay_ms": {
            "p50": percentile(&delays, 50.0),
            "p95": percentile(&delays, 95.0),
            "max": delays.last(),
        },
        "rmse_max": rmse_max,
    })
}

/// The fault size from which on every scenario of these rows (one kind, one joint)
/// is detected, per sign: the smallest positive value such that every scenario with a
/// value at or above it is detected, and the largest negative value such that every
/// scenario at or below it is; None when even the largest of that sign is missed.
fn min_detectable(rows: &[&Row]) -> Value {
    let side = |sign: f64| {
        let mut sizes: Vec<f64> = rows
            .iter()
            .filter_map(|r| r.value)
            .filter(|v| v * sign > 0.0)
            .map(f64::abs)
            .collect();
        sizes.sort_by(f64::total_cmp);
        sizes.dedup();
        let mut best = None;
        for size in sizes.iter().rev() {
            let all = rows
                .iter()
                .filter(|r| r.value == Some(sign * size))
                .all(|r| r.detected == Some(true));
            if !all {
                break;
            }
            best = Some(sign * size);
        }
        best
    };
    json!({ "positive": side(1.0), "negative": side(-1.0) })
}

/// `summary.json`: [`stats`] over all rows, by kind and by joint, and the minimum
/// detectable fault size per kind and joint.
pub fn summary(name: &str, rows: &[Row]) -> Value {
    let all: Vec<&Row> = rows.iter().collect();
    let mut out = match stats(&all) {
        Value::Object(m) => m,
        _ => unreachable!("stats is an object"),
    };
    let mut by_kind = Map::new();
    let mut min_det = Map::new();
    for kind in ["bias", "gain", "none"] {
        let of: Vec<&Row> = rows.iter().filter(|r| r.kind == kind).collect();
        if of.is_empty() {
            continue;
        }
        by_kind.insert(kind.into(), stats(&of));
        if kind != "none" {
            let mut per_joint = Map::new();
            for j in 1..=3 {
                let oj: Vec<&Row> = of.iter().copied().filter(|r| r.joint == Some(j)).collect();
                if !oj.is_empty() {
                    per_joint.insert(j.to_string(), min_detectable(&oj));
                }
            }
            min_det.insert(kind.into(), Value::Object(per_joint));
        }
    }
    let mut by_joint = Map::new();
    for j in 1..=3 {
        let of: Vec<&Row> = rows.iter().filter(|r| r.joint == Some(j)).collect();
        if !of.is_empty() {
            by_joint.insert(j.to_string(), stats(&of));
        }
    }
    out.insert("name".into(), json!(name));
    out.insert("by_kind".into(), Value::Object(by_kind));
    out.insert("by_joint".into(), Value::Object(by_joint));
    out.insert("min_detectable".into(), Value::Object(min_det));
    Value::Object(out)
}

/// The summary as a Markdown table (all, by kind, by joint).
pub fn summary_markdown(s: &Value) -> String {
    let pct = |v: &Value| {
        v.as_f64()
            .map(|x| format!("{:.1} %", 100.0 * x))
            .unwrap_or_else(|| "–".into())
    };
    let ms = |v: &Value| {
        v.as_f64()
            .map(|x| format!("{x:.0}"))
            .unwrap_or_else(|| "–".into())
    };
    let sci = |v: &Value| {
        v.as_f64()
            .map(|x| format!("{x:.2e}"))
            .unwrap_or_else(|| "–".into())
    };
    let mut out = String::from(
        "| scenarios | n | diverged | detected | isolated | false alarms | delay p50 / p95 / max (ms) | RMSE max (rad) |\n|---|---|---|---|---|---|---|---|\n",
    );
    let mut line = |label: String, v: &Value| {
        out.push_str(&format!(
            "| {label} | {} | {} | {} | {} | {} | {} / {} / {} | {} |\n",
            v["scenarios"],
            v["diverged"],
            pct(&v["detection_rate"]),
            pct(&v["isolation_rate"]),
            pct(&v["false_alarm_rate"]),
            ms(&v["delay_ms"]["p50"]),
            ms(&v["delay_ms"]["p95"]),
            ms(&v["delay_ms"]["max"]),
            sci(&v["rmse_max"]),
        ));
    };
    line("all".into(), s);
    if let Some(m) = s["by_kind"].as_object() {
        for (k, v) in m {
            line(
                if k == "none" {
                    "healthy".into()
                } else {
                    format!("{k} faults")
                },
                v,
            );
        }
    }
    if let Some(m) = s["by_joint"].as_object() {
        for (k, v) in m {
            line(format!("faults on joint {k}"), v);
        }
    }
    if let Some(m) = s["min_detectable"].as_object() {
        out.push_str("\nSmallest fault detected in every scenario from that size on (joint: positive / negative):");
        for (kind, joints) in m {
            let unit = if kind == "bias" { " N.m" } else { "" };
            let show = |v: &Value| match v.as_f64() {
                Some(x) => format!("{x}{unit}"),
                None => "–".into(),
            };
            let parts: Vec<String> = joints
                .as_object()
                .into_iter()
                .flatten()
                .map(|(j, v)| format!("{j}: {} / {}", show(&v["positive"]), show(&v["negative"])))
                .collect();
            out.push_str(&format!(" {kind} {};", parts.join(", ")));
        }
        out.pop();
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::{Fault, FaultKind};

    fn faulty(id: usize, joint: usize, first: [Option<f64>; 3], before: bool) -> Row {
        let s = Scenario {
            id,
            fault: Some(Fault {
                kind: FaultKind::Bias,
                joint,
                value: 3.0,
                time: 5.0,
                rate: None,
            }),
        };
        let o = Outcome {
            first_detection: first,
            flag_before_onset: before,
            samples: 4,
            error_squares: [4e-6, 0.0, 1e-6],
            ..Outcome::default()
        };
        Row::new(&s, &o)
    }

    #[test]
    fn rows_follow_the_definitions_and_read_back() {
        let r = faulty(0, 2, [None, Some(5.004000000000001), None], false);
        assert_eq!(r.first_detection[1], Some(5.004));
        assert_eq!(r.delay_ms, Some(4.0));
        assert_eq!(
            (r.detected, r.isolated, r.false_alarm),
            (Some(true), Some(true), false)
        );
        assert_eq!(r.rmse, [1e-3, 0.0, 5e-4]);
        let r = faulty(1, 2, [Some(7.0), Some(5.01), None], true);
        assert_eq!(
            (r.detected, r.isolated, r.false_alarm),
            (Some(true), Some(false), true)
        );
        let r = faulty(2, 1, [None, None, Some(6.0)], false);
        assert_eq!(
            (r.detected, r.isolated, r.delay_ms),
            (Some(false), Some(false), None)
        );
        let healthy = Row::new(
            &Scenario { id: 3, fault: None },
            &Outcome {
                first_detection: [None, None, Some(0.5)],
                samples: 1,
                ..Outcome::default()
            },
        );
        assert!(healthy.false_alarm);
        assert_eq!((healthy.detected, healthy.isolated), (None, None));
        for row in [r, healthy] {
            let line = row.csv_line();
            assert_eq!(line.matches(',').count(), COLUMNS.len() - 1);
            assert_eq!(Row::parse(line.trim_end()).expect("reads back"), row);
        }
    }

    #[test]
    fn summary_rates_and_percentiles() {
        let rows = vec![
            faulty(0, 1, [Some(5.002), None, None], false),
            faulty(1, 1, [Some(5.010), Some(6.0), None], false),
            faulty(2, 2, [None, None, None], true),
            Row::new(
                &Scenario { id: 3, fault: None },
                &Outcome {
                    samples: 1,
                    ..Outcome::default()
                },
            ),
        ];
        let s = summary("t", &rows);
        assert_eq!(s["scenarios"], 4);
        assert_eq!(
            (s["faulty"].as_u64(), s["healthy"].as_u64()),
            (Some(3), Some(1))
        );
        assert_eq!(s["detection_rate"].as_f64(), Some(2.0 / 3.0));
        assert_eq!(s["isolation_rate"].as_f64(), Some(1.0 / 3.0));
        assert_eq!(s["false_alarm_rate"].as_f64(), Some(0.25));
        assert_eq!(s["delay_ms"]["p50"].as_f64(), Some(2.0));
        assert_eq!(s["delay_ms"]["max"].as_f64(), Some(10.0));
        assert_eq!(s["by_joint"]["1"]["detection_rate"].as_f64(), Some(1.0));
        assert_eq!(s["by_joint"]["2"]["detection_rate"].as_f64(), Some(0.0));
        assert_eq!(
            s["min_detectable"]["bias"]["1"]["positive"].as_f64(),
            Some(3.0)
        );
        assert!(s["min_detectable"]["bias"]["1"]["negative"].is_null());
        assert!(s["min_detectable"]["bias"]["2"]["positive"].is_null());
        assert!(summary_markdown(&s)
            .contains("| all | 4 | 0 | 66.7 % | 33.3 % | 25.0 % | 2 / 10 / 10 |"));
    }
}
