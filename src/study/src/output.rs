//! The study's files: the tables (Markdown, CSV, text), study.json for the plotting
//! script, and one decimated time series per case.

use crate::claims::claims_markdown;
use crate::evaluation::{CaseResult, Stop, Study};
use crate::format::{links, sci};
use crate::scenarios::{Fault, Purpose, CONVERGENCE_BOUND, VARIANTS};
use crate::settings::ControllerSettings;
use crate::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The time series are written every this long (s).
pub const DECIMATION: f64 = 0.01;

/// Table I, II and the fault-free table as Markdown.
pub fn tables_markdown(study: &Study) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# RMSE of the tracking error per link (rad)\n\nMeasured through Puma560.fmu and Aftc.fmu: {} s at h = 1 ms, the arm from rest at q = 0, omega = {} rad/s, RMSE over the whole run. Paper: Van, Ge, Ren, Tables I and II.\n",
        study.stop_time, study.settings.omega
    );
    for t in &study.tables {
        let title = match t.name {
            "I" => format!("Table I: fault δτ1 (`fault_scenario = {}`)", t.fault_item),
            "II" => format!("Table II: fault δτ2 (`fault_scenario = {}`)", t.fault_item),
            _ => "Fault-free runs (no table in the paper)".to_string(),
        };
        let _ = writeln!(s, "## {title}\n");
        if t.fault == Fault::None {
            let _ = writeln!(
                s,
                "| controller | link 1 | link 2 | link 3 | mean |\n|---|---|---|---|---|"
            );
        } else {
            let _ = writeln!(
                s,
                "| controller | link 1 | paper | link 2 | paper | link 3 | paper | mean | paper mean |\n|---|---|---|---|---|---|---|---|---|"
            );
        }
        for r in &t.rows {
            let mut line = format!(
                "| {}{} ",
                r.controller,
                r.status().map_or(String::new(), |st| format!(" ({st})"))
            );
            for i in 0..3 {
                let m = if r.stopped.is_some() {
                    f64::INFINITY
                } else {
                    r.measured[i]
                };
                let _ = write!(line, "| {} ", sci(m));
                if let Some(p) = r.paper {
                    let _ = write!(line, "| {} ", sci(p[i]));
                }
            }
            let _ = write!(line, "| {} ", sci(r.mean()));
            if let Some(p) = r.paper {
                let _ = write!(line, "| {} ", sci(p.iter().sum::<f64>() / 3.0));
            }
            let _ = writeln!(s, "{line}|");
        }
        let _ = writeln!(s);
    }
    s
}

/// The tables as CSV: table, fault_scenario, controller, link, measured, paper, ratio.
pub fn tables_csv(study: &Study) -> String {
    let mut s = String::from("table,fault_scenario,controller,link,rmse_measured,rmse_paper,ratio_measured_to_paper,stopped\n");
    for t in &study.tables {
        for r in &t.rows {
            for i in 0..3 {
                let (p, ratio) = match r.paper {
                    Some(p) => (
                        format!("{:e}", p[i]),
                        format!("{:.4}", r.measured[i] / p[i]),
                    ),
                    None => (String::new(), String::new()),
                };
                let _ = writeln!(
                    s,
                    "{},{},{},{},{:e},{p},{ratio},{}",
                    t.name,
                    t.fault_item,
                    r.controller,
                    i + 1,
                    r.measured[i],
                    r.stopped.is_some()
                );
            }
        }
    }
    s
}

/// The tables as plain text for the terminal.
pub fn tables_text(study: &Study) -> String {
    let mut s = String::new();
    for t in study.tables.iter().filter(|t| t.fault != Fault::None) {
        let _ = writeln!(
            s,
            "\nTable {} - RMSE (rad), fault {} (fault_scenario = {}), measured / paper",
            t.name,
            t.fault.label(),
            t.fault_item
        );
        let _ = writeln!(
            s,
            "{:<16} {:>21} {:>21} {:>21}",
            "controller", "link 1", "link 2", "link 3"
        );
        for r in &t.rows {
            let p = r.paper.unwrap_or([f64::NAN; 3]);
            let m = |i: usize| {
                if r.stopped.is_some() {
                    f64::INFINITY
                } else {
                    r.measured[i]
                }
            };
            let cell = |i: usize| format!("{:>10} / {:<10}", sci(m(i)), sci(p[i]));
            let _ = writeln!(
                s,
                "{:<16} {} {} {}{}",
                r.controller,
                cell(0),
                cell(1),
                cell(2),
                r.status().map_or(String::new(), |st| format!("  ({st})"))
            );
        }
    }
    if let Some(t) = study.tables.iter().find(|t| t.fault == Fault::None) {
        let _ = writeln!(s, "\nFault-free runs - RMSE (rad), no paper values");
        for r in &t.rows {
            let _ = writeln!(
                s,
                "{:<16} {}{}",
                r.controller,
                links(r.measured),
                r.status().map_or(String::new(), |st| format!("  ({st})"))
            );
        }
    }
    s
}

/// The study's metadata for the plotting script (non-finite numbers become null).
pub fn study_json(study: &Study) -> String {
    use serde_json::json;
    let st = &study.settings;
    let cases: Vec<serde_json::Value> = study
        .results
        .iter()
        .map(|r| {
            let c = &r.case;
            let (purpose, variant) = match c.purpose {
                Purpose::Table(v) => ("table", VARIANTS[v].0),
                Purpose::Velocity => ("velocity", "AFTC-STW"),
                Purpose::Surface => ("surface", "AFTC-STW"),
            };
            json!({
                "id": c.id,
                "label": c.label,
                "purpose": purpose,
                "controller": variant,
                "fault": c.fault.item(study.options.loss),
                "surface": c.surface,
                "velocity_source": c.velocity_source,
                "encoder": c.encoder,
                "q0": c.q0,
                "stopped": r.trace.stopped,
                "stopped_at": Stop::of(&r.trace).map(|stop| stop.at),
                "rmse": r.trace.rmse(0.0),
                "elapsed": r.elapsed.as_secs_f64(),
            })
        })
        .collect();
    let convergence: Vec<serde_json::Value> = study
        .convergence
        .iter()
        .map(|c| {
            json!({
                "surface": c.surface,
                "q0": c.q0,
                "id": c.case_id,
                "all": c.all,
                "per_link": c.per_link,
                "stopped_at": c.stopped.as_ref().map(|stop| stop.at),
            })
        })
        .collect();
    let document = json!({
        "stop_time": study.stop_time,
        "step": study.step,
        "decimation": DECIMATION,
        "omega": st.omega,
        "loss": study.options.loss,
        "detection": st.detection,
        "threshold": st.threshold,
        "torque_threshold": st.torque_threshold,
        "convergence_bound": CONVERGENCE_BOUND,
        "fault_times": {
            "none": [],
            "paper1": [10.0],
            "paper2": [10.0, 20.0],
            "paper2Loss": [10.0, 20.0],
        },
        "cases": cases,
        "convergence": convergence,
    });
    let mut text = serde_json::to_string_pretty(&document).expect("a JSON value serializes");
    text.push('\n');
    text
}

/// One case's time series, every [`DECIMATION`] s (and the last sample): time, q,
/// q_ref (= q - error), error, qd (plant), qd_est (the controller's estimate recovered
/// from `sliding`), tau, residual, fault_estimate, sliding, detected.
pub fn series_csv(r: &CaseResult, settings: &ControllerSettings, step: f64) -> String {
    let t = &r.trace;
    let stride = ((DECIMATION / step).round() as usize).max(1);
    let mut s = String::from("time");
    for name in [
        "q",
        "q_ref",
        "error",
        "qd",
        "qd_est",
        "tau",
        "residual",
        "fault_estimate",
        "sliding",
        "detected",
    ] {
        for i in 1..=3 {
            let _ = write!(s, ",{name}{i}");
        }
    }
    s.push('\n');
    let n = t.time.len();
    for k in (0..n).filter(|k| k % stride == 0 || k + 1 == n) {
        let e = t.error[k];
        let q = t.q[k];
        let est = settings.velocity_estimate(r.case.surface, t.time[k], e, t.sliding[k]);
        let _ = write!(s, "{}", t.time[k]);
        let mut put = |x: [f64; 3]| {
            for v in x {
                let _ = write!(s, ",{v:e}");
            }
        };
        put(q);
        put([q[0] - e[0], q[1] - e[1], q[2] - e[2]]);
        put(e);
        put(t.qd[k]);
        put(est);
        put(t.tau[k]);
        put(t.residual[k]);
        put(t.fault_estimate[k]);
        put(t.sliding[k]);
        for d in t.detected[k] {
            let _ = write!(s, ",{}", d as u8);
        }
        s.push('\n');
    }
    s
}

/// Writes tables.csv, tables.md, claims.md, study.json and series/<id>.csv into `out`.
pub fn write_outputs(study: &Study, out: &Path) -> Result<Vec<PathBuf>, Error> {
    let series = out.join("series");
    std::fs::create_dir_all(&series).map_err(Error::io(&series))?;
    let mut written = Vec::new();
    let mut write = |path: PathBuf, text: String| -> Result<(), Error> {
        std::fs::write(&path, text).map_err(Error::io(&path))?;
        written.push(path);
        Ok(())
    };
    write(out.join("tables.csv"), tables_csv(study))?;
    write(out.join("tables.md"), tables_markdown(study))?;
    write(out.join("claims.md"), claims_markdown(study))?;
    write(out.join("study.json"), study_json(study))?;
    for r in &study.results {
        write(
            series.join(format!("{}.csv", r.case.id)),
            series_csv(r, &study.settings, study.step),
        )?;
    }
    Ok(written)
}
