//! The paper's claims, judged on the study's runs, and their reports.

use crate::evaluation::{is_singularity, Claim, Convergence, Row, Stop, Study, Table};
use crate::format::{links, opt_time, sci};
use crate::scenarios::{
    Fault, CONVERGENCE_BOUND, DETECTION_WINDOW, ENCODER_RESOLUTION, OFFSET, STARTUP,
};
use std::fmt::Write as _;

/// `table NAME: mean RMSE A a vs B b, C c` for the rows of `t` compared.
fn mean_rmse_line(t: &Table, first: (&str, &Row), others: &[(&str, &Row)]) -> String {
    let others: Vec<String> = others
        .iter()
        .map(|(name, r)| format!("{name} {}", sci(r.mean())))
        .collect();
    format!(
        "table {}: mean RMSE {} {} vs {}",
        t.name,
        first.0,
        sci(first.1.mean()),
        others.join(", ")
    )
}

/// The paper's claims, judged on the study's runs.
pub fn claims(study: &Study) -> Vec<Claim> {
    let mut out = Vec::new();
    let tables: Vec<&Table> = study.tables.iter().collect();
    // 1. AFTC beats its PFTC twin.
    for law in ["Continuous", "Sigmoid", "STW"] {
        let mut checks = Vec::new();
        for t in &tables {
            let (Some(a), Some(p)) = (t.row(&format!("AFTC-{law}")), t.row(&format!("PFTC-{law}")))
            else {
                continue;
            };
            let ok = a.mean() < p.mean();
            let per_link = (0..3).filter(|&i| a.measured[i] < p.measured[i]).count();
            checks.push((
                ok,
                format!(
                    "{} ({}; lower on {per_link}/3 links; max {} vs {})",
                    mean_rmse_line(t, ("AFTC", a), &[("PFTC", p)]),
                    if ok { "lower" } else { "NOT lower" },
                    sci(a.max()),
                    sci(p.max())
                ),
            ));
        }
        out.extend(Claim::judged(
            format!(
                "AFTC-{law} has a lower RMSE than PFTC-{law} (criterion: mean over the three links, in Tables I, II and the fault-free runs)"
            ),
            checks,
        ));
    }
    // 2. Super-twisting beats the continuous and sigmoid laws.
    for family in ["PFTC", "AFTC"] {
        let mut checks = Vec::new();
        for t in tables.iter().filter(|t| t.fault != Fault::None) {
            let get = |law: &str| t.row(&format!("{family}-{law}"));
            let (Some(s), Some(c), Some(g)) = (get("STW"), get("Continuous"), get("Sigmoid"))
            else {
                continue;
            };
            let ok = s.mean() < c.mean() && s.mean() < g.mean();
            checks.push((
                ok,
                format!(
                    "{} ({})",
                    mean_rmse_line(t, ("STW", s), &[("Continuous", c), ("Sigmoid", g)]),
                    if ok { "lowest" } else { "NOT lowest" }
                ),
            ));
        }
        out.extend(Claim::judged(
            format!(
                "within {family}, super-twisting beats the continuous and sigmoid laws (criterion: mean RMSE over the links, Tables I and II)"
            ),
            checks,
        ));
    }
    // 3. CTC is worst.
    {
        let mut checks = Vec::new();
        for t in tables.iter().filter(|t| t.fault != Fault::None) {
            let Some(ctc) = t.row("CTC") else { continue };
            let worst_other = t
                .rows
                .iter()
                .filter(|r| r.controller != "CTC")
                .max_by(|a, b| a.mean().total_cmp(&b.mean()));
            if let Some(w) = worst_other {
                let ok = ctc.mean() > w.mean();
                checks.push((
                    ok,
                    format!(
                        "table {}: CTC mean RMSE {} vs the worst other, {} {} ({})",
                        t.name,
                        sci(ctc.mean()),
                        w.controller,
                        sci(w.mean()),
                        if ok { "CTC worst" } else { "CTC NOT worst" }
                    ),
                ));
            }
        }
        out.extend(Claim::judged(
            "CTC has the largest RMSE (criterion: mean over the links, Tables I and II)".into(),
            checks,
        ));
    }
    // 4. Fault detection and isolation (AFTC-STW runs, fault_detected outputs).
    for d in &study.detections {
        let onsets = d.fault.onsets();
        let mut holds = true;
        let mut ev = Vec::new();
        for i in 0..3 {
            let alarm = d.false_alarm[i].map_or(String::new(), |t| {
                format!(
                    ", WRONGLY flagged at {t:.3} s ({:.3} s in all)",
                    d.time_up_after_startup[i]
                )
            });
            holds &= d.false_alarm[i].is_none();
            match onsets[i] {
                Some(on) if on < study.stop_time => {
                    let after = d.first_after_onset[i];
                    let timely = after.is_some_and(|t| t <= on + DETECTION_WINDOW);
                    holds &= timely;
                    ev.push(format!(
                        "joint {}: fault at {on} s, first flagged {}{}{alarm}",
                        i + 1,
                        opt_time(after),
                        after.map_or(String::new(), |t| format!(
                            " (delay {:.0} ms, up {:.2} s of the {:.2} s after the onset)",
                            (t - on) * 1e3,
                            d.time_up_after_startup[i],
                            study.stop_time - on
                        )),
                    ));
                }
                Some(on) => ev.push(format!(
                    "joint {}: fault at {on} s is after the end of the run ({} s), not checked{alarm}",
                    i + 1,
                    study.stop_time,
                )),
                None => ev.push(format!(
                    "joint {}: healthy, {}",
                    i + 1,
                    if alarm.is_empty() {
                        "never flagged after the start-up".to_string()
                    } else {
                        alarm.trim_start_matches(", ").to_string()
                    }
                )),
            }
        }
        let statement = match d.fault {
            Fault::None => "fault-free: no actuator is flagged".to_string(),
            Fault::Paper1 => "δτ1 is detected and isolated on joint 1 only".to_string(),
            Fault::Paper2 => format!(
                "δτ2 ({}) is detected and isolated on joints 2 (from 10 s) and 3 (from 20 s) only",
                d.fault.item(study.options.loss)
            ),
        };
        out.push(Claim {
            statement: format!(
                "{statement} (AFTC-STW, fault_detected with detection = {}, from t = {STARTUP} s; timely = within {DETECTION_WINDOW} s of the onset)",
                study.settings.detection
            ),
            holds,
            evidence: ev,
        });
    }
    // The start-up from rest, which the claims above leave out.
    if let Some(d) = study.detections.iter().find(|d| d.fault == Fault::None) {
        let flagged: Vec<String> = (0..3)
            .filter_map(|i| {
                d.startup[i]
                    .map(|(a, b)| format!("joint {}: flagged between {a:.3} s and {b:.3} s", i + 1))
            })
            .collect();
        out.push(Claim {
            statement: format!(
                "no false alarm during the start-up from rest (t < {STARTUP} s, fault-free AFTC-STW run; the paper's Fig. 2 shows no crossing, but its arm may not start from rest)"
            ),
            holds: flagged.is_empty(),
            evidence: if flagged.is_empty() {
                vec!["no flag is up before the start-up ends".into()]
            } else {
                flagged
            },
        });
    }
    // 5. Surfaces (Fig. 11), from q = 0 and from q0 = OFFSET.
    let describe = |c: &Convergence| {
        let mut s = format!(
            "{}: converged at {} (per link {}, {}, {}; largest |e| before the fault {})",
            c.surface,
            opt_time(c.all),
            opt_time(c.per_link[0]),
            opt_time(c.per_link[1]),
            opt_time(c.per_link[2]),
            links(c.max_error)
        );
        if let Some(stop) = &c.stopped {
            let _ = write!(
                s,
                ", stopped at t = {:.3} s (the FMU refused to go on)",
                stop.at
            );
        }
        s
    };
    for q0 in [None, Some(OFFSET)] {
        let conv = |s: &str| {
            study
                .convergence
                .iter()
                .find(|c| c.surface == s && c.q0 == q0)
        };
        let start = match q0 {
            None => "from rest at q = 0".to_string(),
            Some(x) => format!("from rest at q0 = {x} rad on every joint"),
        };
        if let (Some(nf), Some(nt)) = (conv("NFTSM"), conv("NTSM")) {
            let holds = match (nf.all, nt.all) {
                (Some(a), Some(b)) => a < b,
                (Some(_), None) => true,
                _ => false,
            };
            out.push(Claim {
                statement: format!(
                    "NFTSM converges faster than NTSM, {start}, under δτ1 (convergence time: first time after which |e| < {CONVERGENCE_BOUND} rad on all links, until the fault at 10 s)"
                ),
                holds,
                evidence: vec![describe(nf), describe(nt)],
            });
        }
        if let (Some(nf), Some(ft)) = (conv("NFTSM"), conv("FTSM")) {
            // "As fast as": within 20 % or 0.1 s of FTSM's time, whichever is larger.
            let (holds, note) = match (nf.all, ft.all) {
                (Some(a), Some(b)) => (
                    a <= b + (0.2 * b).max(0.1),
                    format!(
                        "criterion: NFTSM time <= FTSM time + max(20 %, 0.1 s); difference {:+.3} s",
                        a - b
                    ),
                ),
                (Some(a), None) if ft.stopped.as_ref().is_some_and(|s| s.at <= a) => (
                    true,
                    "FTSM hit its singularity before NFTSM had converged; NFTSM converged without one"
                        .to_string(),
                ),
                (Some(_), None) => (true, "FTSM did not converge in the window".to_string()),
                (None, _) => (false, "NFTSM did not converge".to_string()),
            };
            out.push(Claim {
                statement: format!("NFTSM converges as fast as FTSM, {start}, under δτ1"),
                holds,
                evidence: vec![describe(nf), describe(ft), note],
            });
            out.push(Claim {
                statement: format!(
                    "NFTSM runs without FTSM's singularity, {start} (the NFTSM run completes; FTSM may end in fmi2Discard)"
                ),
                holds: nf.stopped.is_none(),
                evidence: vec![
                    match &nf.stopped {
                        None => "NFTSM: ran to the end".to_string(),
                        Some(stop) => format!("NFTSM: stopped: {}", stop.message),
                    },
                    match &ft.stopped {
                        Some(Stop { message: m, at: t }) => format!(
                            "FTSM: stopped at t = {t:.3} s{}: {}",
                            if is_singularity(m) { " by its singularity" } else { "" },
                            m.lines().next().unwrap_or("")
                        ),
                        None => "FTSM: ran to the end (no singularity met in this run)".to_string(),
                    },
                ],
            });
        }
    }
    // 6. SOED vs BD (Fig. 7).
    for encoder in [None, Some(ENCODER_RESOLUTION)] {
        let vel = |src: &str| {
            study
                .velocity
                .iter()
                .find(|v| v.velocity_source == src && v.encoder == encoder)
        };
        let (Some(so), Some(bd)) = (vel("SOED"), vel("backwardDifference")) else {
            continue;
        };
        let mean = |x: [f64; 3]| x.iter().sum::<f64>() / 3.0;
        let holds = mean(so.estimate_rms) < mean(bd.estimate_rms);
        let measurement = match encoder {
            None => "the ideal angle of the plant (no encoder_resolution)".to_string(),
            Some(r) => format!("an 18-bit encoder (encoder_resolution = {r:.4e} rad)"),
        };
        out.push(Claim {
            statement: format!(
                "SOED estimates the velocity better than backward differences, measuring {measurement} (criterion: mean over joints of the RMS velocity estimation error, t >= 1 s, δτ1; the estimate is recovered from the `sliding` and `error` outputs)"
            ),
            holds,
            evidence: vec![
                format!(
                    "RMS estimation error (rad/s): SOED {} vs BD {}",
                    links(so.estimate_rms),
                    links(bd.estimate_rms)
                ),
                format!(
                    "largest estimation error (rad/s): SOED {} vs BD {}",
                    links(so.estimate_max),
                    links(bd.estimate_max)
                ),
                format!(
                    "tracking RMSE (rad): SOED {} vs BD {}",
                    links(so.rmse),
                    links(bd.rmse)
                ),
                format!(
                    "residual noise (RMS step change of the TDE residual H̄, `residual`, on [1, 10) s, rad/s²): SOED {} vs BD {}",
                    links(so.residual_noise),
                    links(bd.residual_noise)
                ),
            ],
        });
    }
    out
}

/// The claims as Markdown.
pub fn claims_markdown(study: &Study) -> String {
    let held = study.claims.iter().filter(|c| c.holds).count();
    let mut s = format!(
        "# The paper's claims, checked through the FMUs\n\n{held} of {} hold. Runs: {} s at h = 1 ms from rest at q = 0, omega = {} rad/s, fault 2 as `{}`. RMSE over the whole run.\n\n",
        study.claims.len(),
        study.stop_time,
        study.settings.omega,
        Fault::Paper2.item(study.options.loss)
    );
    let _ = writeln!(
        s,
        "Readings: a table row that ended early (fmi2Discard) counts as diverged, worse than any finite RMSE. \
         Detection is judged on `fault_detected` of the AFTC-STW runs from t = {STARTUP} s on (the start-up from rest is a claim of its own), \
         a fault counting as detected when its flag rises within {DETECTION_WINDOW} s of the onset. \
         The convergence time is the first time after which |e| < {CONVERGENCE_BOUND} rad on every link until the fault at 10 s. \
         The velocity estimate is recovered from the controller's `sliding` and `error` outputs (s is strictly monotone in de/dt).\n"
    );
    for c in &study.claims {
        let _ = writeln!(
            s,
            "{}",
            c.render(&format!("- **{}**:", c.verdict()), "  - ")
        );
    }
    s
}

/// The claims as plain text for the terminal.
pub fn claims_text(study: &Study) -> String {
    let mut s = String::from("\nClaims of the paper\n");
    for c in &study.claims {
        let _ = writeln!(s, "{}", c.render(&format!("{:<5}", c.verdict()), "      "));
    }
    s
}
