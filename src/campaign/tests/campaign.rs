//! Campaigns through the packaged FMUs: the loop is the project's closed loop, rows
//! do not depend on threads, a diverging scenario is recorded, the parameter tables
//! are checked against the FMUs, and an interrupted campaign resumes to the same file.

use campaign::output::{self, Row};
use campaign::run::{run_scenario, Fmus};
use campaign::spec::Campaign;
use cosim::closed_loop::{run_fmus, Scenario};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

fn fmus() -> &'static Fmus {
    static F: OnceLock<Fmus> = OnceLock::new();
    F.get_or_init(|| {
        fmu_build::ensure_packaged();
        Fmus::load(&fmu_build::fmu_dir()).expect("packaged FMUs load")
    })
}

fn scratch(name: &str) -> PathBuf {
    let d = fmu_build::target_dir()
        .join("campaign-tests")
        .join(format!("{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("scratch folder");
    d
}

fn campaign(text: &str) -> Campaign {
    Campaign::parse(text, "test.toml").expect("valid campaign")
}

#[test]
fn one_scenario_is_the_projects_closed_loop_to_the_bit() {
    let c = campaign(
        "name = \"loop\"\nduration = 2.5\nstep = 1e-3\nstart = \"reference\"\n[[grid]]\nkind = \"bias\"\njoint = [1, 2]\nvalue = [12.0]\ntime = [1.0]\nrate = [50.0]\n[[grid]]\nkind = \"none\"\ncount = 1\n",
    );
    let (plant, ctrl) = fmu_build::packaged_fmus();
    for s in &c.scenarios {
        let o = run_scenario(fmus(), &c, s).expect("runs");
        let mut reference = Scenario::paper();
        reference.stop_time = c.duration;
        reference.plant = c.plant_parameters(s);
        let trace = run_fmus(plant, ctrl, &reference).expect("reference loop");
        assert_eq!(o.samples, trace.time.len());
        let row = Row::new(s, &o);
        assert_eq!(row.rmse, trace.rmse(0.0), "scenario {}", s.id);
        let onset = s.fault.map_or(0.0, |f| f.time);
        assert_eq!(o.first_detection, trace.first_detection(onset));
        match s.fault {
            Some(f) => {
                // 12 N.m, well above every threshold: found on its own joint, alone.
                assert_eq!(row.detected, Some(true), "{row:?}");
                assert_eq!(row.isolated, Some(true), "{row:?}");
                let delay = row.delay_ms.expect("a delay");
                assert!(delay > 0.0 && delay < 100.0, "{row:?}");
                assert_eq!(f.rate, Some(50.0));
            }
            None => assert!(!row.false_alarm, "healthy run flagged: {row:?}"),
        }
        assert!(!row.false_alarm);
    }
}

#[test]
fn a_step_pattern_runs_on_its_own_grid() {
    let c = campaign(
        "name = \"pattern\"\nduration = 3.0\nstep = [1e-3, 2e-3]\nstart = \"reference\"\n[[grid]]\nkind = \"bias\"\njoint = 2\nvalue = 25.0\ntime = 1.5\n",
    );
    let o = run_scenario(fmus(), &c, &c.scenarios[0]).expect("runs");
    assert_eq!(o.samples, c.communication_points().len());
    assert_eq!(o.samples, 2000);
    assert_eq!(o.diverged, None);
    // The pattern's communication points: 0, 1, 3, 4, 6, ... ms.
    let p = c.communication_points();
    assert_eq!((p[1].0, p[1].1, p[2].1), (1e-3, 2e-3, 1e-3));
    assert!((p[2].0 - 3e-3).abs() < 1e-15 && (p[3].0 - 4e-3).abs() < 1e-15);
    let row = Row::new(&c.scenarios[0], &o);
    assert_eq!(
        row.first_detection[1].map(|t| t >= 1.5),
        Some(true),
        "{row:?}"
    );
}

#[test]
fn parameter_tables_are_checked_against_the_fmus() {
    let grid = "[[grid]]\nkind = \"none\"\ncount = 1\n";
    for (tables, want) in [
        (
            "[controller]\nnot_a_gain = 1.0\n",
            "line 6: `controller.not_a_gain`: Aftc has no variable",
        ),
        (
            "[plant]\n\"q[1]\" = 1.0\n",
            "line 6: `plant.q[1]`: a output of Puma560, not a parameter",
        ),
        (
            "[controller]\nsurface = \"helical\"\n",
            "line 6: `controller.surface`: helical is not an item",
        ),
        ("[controller]\nK1 = true\n", "line 6: `controller.K1`"),
        ("[controller]\nl = 8.0\n", "refused"),
    ] {
        let text =
            format!("name = \"t\"\nduration = 0.1\nstep = 1e-3\nstart = \"rest\"\n{tables}{grid}");
        let c = campaign(&text);
        let e = campaign::check_parameters(fmus(), &c)
            .expect_err(tables)
            .to_string();
        assert!(e.contains(want), "{e:?} does not contain {want:?}");
    }
    let ok = campaign(&format!(
        "name = \"t\"\nduration = 0.1\nstep = 1e-3\nstart = \"rest\"\n[controller]\nK1 = 5.5\nreaching = \"sigmoid\"\n[plant]\n\"q0[2]\" = 0.3\nuncertainty = false\n{grid}"
    ));
    campaign::check_parameters(fmus(), &ok).expect("valid tables");
}

const SMALL: &str = "name = \"small\"\nduration = 1.5\nstep = 1e-3\nstart = \"reference\"\n[[grid]]\nkind = [\"bias\", \"gain\"]\njoint = [1, 2, 3]\nvalue = [-0.5, 10.0]\ntime = [0.7]\n[[grid]]\nkind = \"none\"\ncount = 2\n";

#[test]
fn threads_do_not_change_rows_and_a_divergence_is_recorded() {
    let c = campaign(SMALL);
    let (one, two) = (scratch("jobs1"), scratch("jobs2"));
    let r1 = campaign::run_local(fmus(), &c, &one, 1, false, false).expect("1 thread");
    let r2 = campaign::run_local(fmus(), &c, &two, 2, false, false).expect("2 threads");
    assert!(r1.complete && r2.complete);
    let csv = std::fs::read_to_string(one.join("scenarios.csv")).expect("csv");
    assert_eq!(
        csv,
        std::fs::read_to_string(two.join("scenarios.csv")).expect("csv")
    );
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(output::COLUMNS.join(",").as_str()));
    let rows: Vec<Row> = lines.map(|l| Row::parse(l).expect("row")).collect();
    assert_eq!(rows.len(), c.scenarios.len());
    assert!(rows.iter().enumerate().all(|(i, r)| r.id == i));
    // A gain of +10 (an actuator eleven times as strong) on joint 3 makes the loop
    // diverge: recorded with the time of the refused step, the campaign goes on.
    let wild = rows
        .iter()
        .find(|r| r.kind == "gain" && r.joint == Some(3) && r.value == Some(10.0))
        .expect("row");
    let t = wild.diverged.expect("diverged");
    assert!(t > 0.7 && t < 1.5, "{wild:?}");
    let s = r1.summary.expect("summary");
    assert_eq!(s["scenarios"], 14);
    assert_eq!(s["healthy"], 2);
    assert!(s["diverged"].as_u64().expect("count") >= 1);
    assert_eq!(s["false_alarm_rate"].as_f64(), Some(0.0));
    let bias = &s["by_kind"]["bias"];
    assert_eq!(bias["detection_rate"].as_f64(), Some(0.5), "{bias}");
    assert_eq!(
        std::fs::read_to_string(one.join("summary.json")).expect("summary"),
        std::fs::read_to_string(two.join("summary.json")).expect("summary")
    );
    // A folder holding a campaign is not overwritten without --resume.
    let e = campaign::run_local(fmus(), &c, &one, 1, false, false).expect_err("refused");
    assert!(matches!(e, campaign::Error::Folder(_)), "{e:?}");
    assert!(e.to_string().contains("--resume"), "{e}");
}

fn rows_in(path: &Path) -> usize {
    std::fs::read_to_string(path)
        .map(|t| t.matches('\n').count().saturating_sub(1))
        .unwrap_or(0)
}

#[test]
fn an_interrupted_campaign_resumes_to_the_same_file() {
    let text = "name = \"resume\"\nduration = 4.0\nstep = 1e-3\nstart = \"reference\"\n[[grid]]\nkind = [\"bias\", \"gain\"]\njoint = [1, 2, 3]\nvalue = [-0.6, 0.3, 3.0, 9.0]\ntime = [1.0, 2.5]\nrate = [5.0, 100.0]\n[[grid]]\nkind = \"none\"\ncount = 4\n";
    let dir = scratch("resume");
    let file = dir.join("resume.toml");
    std::fs::write(&file, text).expect("campaign file");
    let c = Campaign::load(&file).expect("valid");
    let reference = dir.join("reference");
    campaign::run_local(fmus(), &c, &reference, 2, false, false).expect("uninterrupted run");

    let out = dir.join("interrupted");
    let mut child = campaign_run(&file, &out)
        .args([
            "--jobs",
            "1",
            "--quiet",
            "--fmus",
            fmu_build::fmu_dir().to_str().expect("utf-8"),
        ])
        .spawn()
        .expect("campaign runs");
    let csv = out.join("scenarios.csv");
    let start = Instant::now();
    while rows_in(&csv) < 3 && start.elapsed() < Duration::from_secs(60) {
        std::thread::sleep(Duration::from_millis(2));
    }
    // SAFETY: signalling the child this test started, by its pid.
    unsafe { libc::kill(child.id() as libc::pid_t, libc::SIGINT) };
    let status = child.wait().expect("child exits");
    assert_eq!(status.code(), Some(130), "an interrupt exits with 130");
    let partial = std::fs::read_to_string(&csv).expect("csv");
    assert!(partial.ends_with('\n'), "only whole lines");
    let done = rows_in(&csv);
    assert!(
        done >= 3 && done < c.scenarios.len(),
        "{done} rows: not interrupted mid-way"
    );
    assert!(!out.join("summary.json").exists());
    // A crash in the middle of an append leaves a torn last line: dropped on resume.
    std::fs::write(&csv, format!("{partial}17,bias,2,3.0")).expect("torn line");

    let again = campaign_run(&file, &out)
        .args(["--quiet"])
        .output()
        .expect("runs");
    assert!(
        !again.status.success(),
        "a folder with results needs --resume"
    );
    assert!(String::from_utf8_lossy(&again.stderr).contains("--resume"));
    let other = dir.join("other.toml");
    std::fs::write(&other, text.replace("count = 4", "count = 5")).expect("file");
    let wrong = campaign_run(&other, &out)
        .args(["--resume"])
        .output()
        .expect("runs");
    assert!(!wrong.status.success());
    assert!(String::from_utf8_lossy(&wrong.stderr).contains("holds another campaign"));

    let resumed = campaign_run(&file, &out)
        .args(["--resume", "--quiet"])
        .output()
        .expect("runs");
    assert_succeeded(&resumed);
    for name in ["scenarios.csv", "summary.json"] {
        assert_eq!(
            std::fs::read_to_string(out.join(name)).expect("resumed"),
            std::fs::read_to_string(reference.join(name)).expect("reference"),
            "{name} of the resumed campaign differs from the uninterrupted one"
        );
    }
}

#[test]
fn a_batch_prints_the_rows_of_its_ids() {
    let dir = scratch("batch");
    let file = dir.join("small.toml");
    std::fs::write(&file, SMALL).expect("file");
    let c = Campaign::load(&file).expect("valid");
    let out = Command::new(env!("CARGO_BIN_EXE_campaign"))
        .args([
            "batch",
            "-",
            "--ids",
            "1,4-6",
            "--fmus",
            fmu_build::fmu_dir().to_str().expect("utf-8"),
        ])
        .stdin(std::fs::File::open(&file).expect("file"))
        .output()
        .expect("runs");
    assert_succeeded(&out);
    let text = String::from_utf8(out.stdout).expect("utf-8");
    let ids: Vec<usize> = text
        .lines()
        .map(|l| Row::parse(l).expect("row").id)
        .collect();
    assert_eq!(ids, [1, 4, 5, 6]);
    assert_eq!(
        text,
        campaign::run_batch(fmus(), &c, &[1, 4, 5, 6]).expect("in process")
    );
    assert!(campaign::parse_ids("3-40", c.scenarios.len()).is_err());
}

/// `campaign run FILE --out OUT`, for more arguments.
/// A run of the campaign binary that succeeded, or its stderr.
fn assert_succeeded(out: &std::process::Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

fn campaign_run(file: &std::path::Path, out: &std::path::Path) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_campaign"));
    command.arg("run").arg(file).arg("--out").arg(out);
    command
}
