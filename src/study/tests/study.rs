//! The section V study runner (`study`, the `study` binary) on the
//! packaged FMUs: a quick study (12 s runs), the full 30 s study with its output
//! files, the velocity estimate recovered from the FMU outputs, FTSM's discard, and
//! the command line.

use cosim::closed_loop::Scenario;
use fmi2_host::Fmu;
use std::path::PathBuf;
use std::sync::OnceLock;
use study::{self, Case, Fault, Options, Purpose, Study, VARIANTS};

fn fmus() -> &'static (Fmu, Fmu) {
    fmu_build::packaged_fmus()
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("study-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temporary folder");
    dir
}

fn run(o: &Options) -> Study {
    let (p, c) = fmus();
    study::run_study_with(p, c, o).expect("the study runs")
}

fn quick() -> &'static Study {
    static QUICK: OnceLock<Study> = OnceLock::new();
    QUICK.get_or_init(|| {
        run(&Options {
            quick: true,
            progress: false,
            ..Options::default()
        })
    })
}

fn check_tables(s: &Study) {
    for name in ["I", "II", "fault-free"] {
        let t = s
            .table(name)
            .unwrap_or_else(|| panic!("table {name} missing"));
        let names: Vec<&str> = t.rows.iter().map(|r| r.controller).collect();
        let expected: Vec<&str> = VARIANTS.iter().map(|v| v.0).collect();
        assert_eq!(names, expected, "table {name} rows");
        for r in &t.rows {
            assert!(
                r.measured.iter().all(|x| x.is_finite() && *x > 0.0),
                "table {name}, {}: RMSE {:?}",
                r.controller,
                r.measured
            );
            assert_eq!(r.paper.is_some(), name != "fault-free");
        }
    }
    assert_eq!(
        s.table("I").unwrap().rows[0].paper,
        Some(study::PAPER_TABLE_I[0])
    );
    assert_eq!(
        s.table("II").unwrap().rows[6].paper,
        Some(study::PAPER_TABLE_II[6])
    );
}

fn check_fault_1_isolated(s: &Study) {
    let d = s
        .detections
        .iter()
        .find(|d| d.fault == Fault::Paper1)
        .expect("detection summary of δτ1");
    let t1 = d.first_after_onset[0].expect("actuator 1 flagged after the fault");
    assert!((10.0..=10.05).contains(&t1), "actuator 1 flagged at {t1} s");
    assert_eq!(
        d.false_alarm, [None; 3],
        "false alarms after the start-up: {d:?}"
    );
    assert_eq!(d.first_after_onset[1], None);
    assert_eq!(d.first_after_onset[2], None);
}

#[test]
fn quick_study_fills_the_tables_and_isolates_fault_1() {
    let s = quick();
    assert_eq!(s.stop_time, 12.0);
    assert_eq!(s.results.len(), study::cases(&s.options).len());
    for r in &s.results {
        let t = &r.trace;
        // A run either reaches the end or stopped with a discard (recorded, not an error).
        let end = t.time.last().copied().unwrap_or(0.0);
        assert!(
            t.stopped.is_some() || (end - (s.stop_time - s.step)).abs() < 1e-9,
            "{}: ends at {end}",
            r.case.id
        );
    }
    check_tables(s);
    // AFTC-STW under δτ1: from rest, joint 2 starts with an error rate of omega; the
    // 12 s RMSE keeps that transient, the RMSE after 1 s does not.
    let r = s.result("AFTC-STW_paper1").expect("AFTC-STW δτ1 run");
    let row = s.table("I").unwrap().row("AFTC-STW").unwrap();
    assert!(row.mean() < 1e-3, "mean RMSE {:?}", row.measured);
    let after = r.trace.rmse(1.0);
    assert!(after.iter().all(|x| *x < 1e-3), "RMSE after 1 s {after:?}");
    check_fault_1_isolated(s);
    // δτ2: actuator 2 is flagged from 10 s; the 20 s part is beyond a quick run.
    let d2 = s
        .detections
        .iter()
        .find(|d| d.fault == Fault::Paper2)
        .unwrap();
    let t2 = d2.first_after_onset[1].expect("actuator 2 flagged");
    assert!((10.0..=10.05).contains(&t2), "actuator 2 flagged at {t2} s");
    assert_eq!(d2.false_alarm, [None; 3]);
}

#[test]
fn quick_study_computes_every_claim() {
    let s = quick();
    let statements: Vec<&str> = s.claims.iter().map(|c| c.statement.as_str()).collect();
    for part in [
        "AFTC-Continuous has a lower RMSE than PFTC-Continuous",
        "AFTC-Sigmoid has a lower RMSE than PFTC-Sigmoid",
        "AFTC-STW has a lower RMSE than PFTC-STW",
        "within PFTC, super-twisting beats",
        "within AFTC, super-twisting beats",
        "CTC has the largest RMSE",
        "fault-free: no actuator is flagged",
        "δτ1 is detected and isolated on joint 1 only",
        "δτ2 (paper2) is detected",
        "no false alarm during the start-up",
        "NFTSM converges faster than NTSM, from rest at q = 0",
        "NFTSM converges as fast as FTSM, from rest at q = 0",
        "NFTSM runs without FTSM's singularity",
        "NFTSM converges faster than NTSM, from rest at q0 = 0.3",
        "SOED estimates the velocity better than backward differences, measuring the ideal",
        "SOED estimates the velocity better than backward differences, measuring an 18-bit",
    ] {
        assert!(
            statements.iter().any(|st| st.contains(part)),
            "no claim {part:?} among {statements:#?}"
        );
    }
    for c in &s.claims {
        assert!(!c.evidence.is_empty(), "{}: no evidence", c.statement);
    }
    let text = study::claims_text(s);
    assert_eq!(
        text.matches("HOLDS").count() + text.matches("FAILS").count(),
        s.claims.len()
    );
    // The verdicts that the quick runs settle beyond doubt.
    let verdict = |part: &str| {
        s.claims
            .iter()
            .find(|c| c.statement.contains(part))
            .unwrap()
            .holds
    };
    assert!(verdict("δτ1 is detected and isolated on joint 1 only"));
    assert!(verdict(
        "AFTC-Continuous has a lower RMSE than PFTC-Continuous"
    ));
    // Three surfaces from two starts.
    assert_eq!(s.convergence.len(), 6);
    for c in &s.convergence {
        assert!(c.all.is_some() || c.stopped.is_some(), "{c:?}");
    }
    // Two velocity sources with two measurements.
    assert_eq!(s.velocity.len(), 4);
}

#[test]
fn full_study_writes_its_files() {
    let out = temp_dir("full");
    let s = run(&Options {
        out: out.clone(),
        progress: false,
        ..Options::default()
    });
    assert_eq!(s.stop_time, 30.0);
    check_tables(&s);
    check_fault_1_isolated(&s);
    // Table I, AFTC-STW: every link below 1e-3 rad over the whole 30 s from rest.
    let row = s.table("I").unwrap().row("AFTC-STW").unwrap();
    assert!(row.measured.iter().all(|x| *x < 1e-3), "{:?}", row.measured);
    let written = study::write_outputs(&s, &out).expect("writes");
    assert_eq!(written.len(), 4 + s.results.len());
    let csv = std::fs::read_to_string(out.join("tables.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 3 * 7 * 3, "{csv}");
    assert!(csv.contains("I,paper1,AFTC-STW,1,"));
    let md = std::fs::read_to_string(out.join("tables.md")).unwrap();
    assert!(md.contains("Table I") && md.contains("Table II") && md.contains("| AFTC-STW |"));
    let claims = std::fs::read_to_string(out.join("claims.md")).unwrap();
    assert_eq!(
        claims.matches("**HOLDS**").count() + claims.matches("**FAILS**").count(),
        s.claims.len()
    );
    let json = std::fs::read_to_string(out.join("study.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&json).expect("study.json is JSON");
    assert_eq!(json["torque_threshold"].as_array().map(Vec::len), Some(3));
    let cases = json["cases"].as_array().expect("cases");
    assert_eq!(cases.len(), s.results.len());
    for (case, r) in cases.iter().zip(&s.results) {
        assert_eq!(case["id"], r.case.id.as_str());
        let rmse: Vec<f64> = case["rmse"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap_or(f64::NAN))
            .collect();
        // The numbers round-trip to the bit (a diverged run's are null).
        for (a, b) in rmse.iter().zip(r.trace.rmse(0.0)) {
            assert!(
                a.to_bits() == b.to_bits() || (a.is_nan() && !b.is_finite()),
                "{}",
                r.case.id
            );
        }
    }
    assert!(cases.iter().any(|c| c["id"] == "AFTC-STW_paper1"));
    // One series per case, every 10 ms plus the last sample.
    let series = std::fs::read_to_string(out.join("series/AFTC-STW_paper1.csv")).unwrap();
    let mut lines = series.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header.len(), 1 + 10 * 3);
    for col in [
        "time",
        "q1",
        "q_ref1",
        "error2",
        "tau3",
        "residual1",
        "fault_estimate1",
        "detected1",
        "qd_est1",
    ] {
        assert!(header.contains(&col), "no column {col}");
    }
    assert_eq!(lines.clone().count(), 3001);
    let row_at_10_02: Vec<&str> = lines
        .find(|l| l.starts_with("10.02,"))
        .expect("row at 10.02 s")
        .split(',')
        .collect();
    let detected1 = header.iter().position(|h| *h == "detected1").unwrap();
    assert_eq!(
        row_at_10_02[detected1], "1",
        "actuator 1 flagged at 10.02 s"
    );
    let _ = std::fs::remove_dir_all(&out);
}

/// With `velocity_source = measured` the controller uses the plant's qd, so the
/// velocity recovered from `sliding` and `error` must equal it: this checks the
/// recovery the Fig. 7 comparison relies on.
#[test]
fn velocity_recovered_from_the_outputs_is_the_controllers() {
    let (p, c) = fmus();
    let settings = study::controller_settings(c, &Vec::new()).expect("settings");
    assert!((settings.omega - std::f64::consts::PI / 5.0).abs() < 1e-15);
    assert_eq!(settings.detection, "torque");
    let case = Case {
        id: "measured".into(),
        label: "measured velocity".into(),
        fault: Fault::Paper1,
        purpose: Purpose::Velocity,
        surface: "NFTSM",
        velocity_source: "measured",
        encoder: None,
        q0: None,
        scenario: Scenario {
            stop_time: 3.0,
            ..Scenario::paper()
        }
        .plant("fault_scenario", "paper1")
        .controller("velocity_source", "measured"),
    };
    let r = study::run_cases(p, c, &[case], 1, false)
        .expect("runs")
        .remove(0);
    assert!(r.trace.stopped.is_none());
    let mut worst = 0.0f64;
    for k in 0..r.trace.time.len() {
        let est = settings.velocity_estimate(
            "NFTSM",
            r.trace.time[k],
            r.trace.error[k],
            r.trace.sliding[k],
        );
        for (x, qd) in est.iter().zip(r.trace.qd[k]) {
            worst = worst.max((x - qd).abs());
        }
    }
    assert!(worst < 1e-9, "recovered velocity off by {worst} rad/s");
}

/// FTSM with the measured velocity from a start where e = 0 and de/dt != 0 meets its
/// singularity at once: the FMU refuses (fmi2Error at initialization; a discard
/// later on), which the runner records as a stopped run, not as an error.
#[test]
fn ftsm_singularity_is_a_recorded_stop() {
    let (p, c) = fmus();
    let case = Case {
        id: "ftsm".into(),
        label: "FTSM singular".into(),
        fault: Fault::Paper1,
        purpose: Purpose::Surface,
        surface: "FTSM",
        velocity_source: "measured",
        encoder: None,
        q0: None,
        scenario: Scenario {
            stop_time: 2.0,
            ..Scenario::paper()
        }
        .on_reference()
        .plant("qd0[1]", 0.5)
        .controller("surface", "FTSM")
        .controller("velocity_source", "measured"),
    };
    let r = study::run_cases(p, c, std::slice::from_ref(&case), 1, false)
        .expect("the singularity is not an error")
        .remove(0);
    let msg = r.trace.stopped.as_deref().expect("FTSM stops");
    assert!(msg.contains("FTSM") && msg.contains("singular"), "{msg}");
    assert!(r.trace.tau.iter().flatten().all(|x| x.is_finite()));
    // Any other refusal stays an error.
    let bad = Case {
        scenario: case.scenario.clone().controller("eta", -1),
        ..case
    };
    let e = study::run_cases(p, c, &[bad], 1, false).expect_err("a negative eta is refused");
    assert!(matches!(e, study::Error::Case { .. }), "{e:?}");
    assert!(e.to_string().contains("ftsm"), "{e}");
}

#[test]
fn command_line_and_params_file() {
    let args = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let o = Options::parse(&args(&[
        "--out",
        "x",
        "--omega",
        "0.0636619772",
        "--loss",
        "--jobs",
        "3",
        "--quick",
    ]))
    .unwrap()
    .unwrap();
    assert_eq!(o.out, PathBuf::from("x"));
    assert_eq!(o.omega, Some(0.0636619772));
    assert!(o.loss && o.quick);
    assert_eq!(o.jobs, Some(3));
    assert!(Options::parse(&args(&["--help"])).unwrap().is_none());
    for bad in [
        &["--bogus"][..],
        &["--omega"],
        &["--omega", "-1"],
        &["--jobs", "0"],
        &["--params", "/nonexistent/file"],
    ] {
        assert!(Options::parse(&args(bad)).is_err(), "{bad:?} accepted");
    }
    let dir = temp_dir("params");
    let file = dir.join("p.txt");
    std::fs::write(
        &file,
        "# gains\ncontroller.lambda1 = 40\n\nplant.encoder_resolution=1e-5  # coarse\n",
    )
    .unwrap();
    let o = Options::parse(&args(&[
        "--params",
        file.to_str().unwrap(),
        "--omega",
        "0.5",
    ]))
    .unwrap()
    .unwrap();
    assert_eq!(
        o.controller,
        vec![("lambda1".to_string(), "40".to_string())]
    );
    assert_eq!(
        o.plant,
        vec![("encoder_resolution".to_string(), "1e-5".to_string())]
    );
    // Applied to every scenario, before the scenario's own selections.
    for c in study::cases(&o) {
        let has = |list: &[(String, String)], n: &str, v: &str| {
            list.iter().any(|(a, b)| a == n && b == v)
        };
        assert!(has(&c.scenario.controller, "lambda1", "40"), "{}", c.id);
        assert!(has(&c.scenario.controller, "omega", "0.5"), "{}", c.id);
        assert!(
            has(&c.scenario.plant, "encoder_resolution", "1e-5"),
            "{}",
            c.id
        );
    }
    let loss = Options {
        loss: true,
        ..Options::default()
    };
    assert!(study::cases(&loss)
        .iter()
        .any(|c| c.id == "AFTC-STW_paper2Loss"));
    assert!(study::parse_params("controller.x").is_err());
    assert!(study::parse_params("other.x=1").is_err());
    let _ = std::fs::remove_dir_all(&dir);
}
