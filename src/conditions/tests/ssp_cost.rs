//! What ssp/README.md's "What it costs" says of the masters, on the packaged FMUs: the
//! rows of `conditions::ssp_cost` (the `ssp-cost` binary prints them), judged by the
//! claims the page makes, not by its printed numbers.

use conditions::ssp_cost::{run, ControllerDefaults, Cost, Master, Order, MASTERS};
use conditions::{paper1_onset, Isolation};
use cosim::closed_loop::{values_for, JacobiMaster, Trace};

/// The tracking goal of the project's importer tests (rad, every joint).
const RMSE_BOUND: f64 = 1e-3;

struct Row {
    master: Master,
    trace: Trace,
    cost: Cost,
}

fn rows() -> (Vec<Row>, ControllerDefaults) {
    let (plant, ctrl) = fmu_build::packaged_fmus();
    let defaults = ControllerDefaults::of(ctrl).expect("the controller's defaults");
    let rows = MASTERS
        .iter()
        .map(|m| {
            let trace = run(plant, ctrl, m).unwrap_or_else(|e| panic!("{}: {e}", m.label));
            let cost = Cost::of(&trace, &defaults);
            println!("{}: {cost:?}", m.label);
            Row {
                master: *m,
                trace,
                cost,
            }
        })
        .collect();
    (rows, defaults)
}

fn row(rows: &[Row], order: Order, with_defaults: bool) -> &Row {
    rows.iter()
        .find(|r| r.master.order == order && r.master.controller.is_empty() == with_defaults)
        .expect("a row of the table")
}

#[test]
fn the_thresholds_are_the_packaged_controllers_defaults() {
    let (_, ctrl) = fmu_build::packaged_fmus();
    let read = ControllerDefaults::of(ctrl).expect("the controller's defaults");
    let (d, v) = values_for::<fmu_models::AftcFmu>(&Vec::new()).expect("start values");
    let start = |name: &str| v.reals[d.by_name(name).expect(name).value_reference as usize];
    assert_eq!(
        read.torque_threshold,
        [1, 2, 3].map(|i| start(&format!("torque_threshold[{i}]")))
    );
    assert_eq!(read.omega, start("omega"));
}

#[test]
fn the_pages_claims_hold() {
    let (rows, defaults) = rows();
    let onset = paper1_onset();
    let h = 1e-3;
    let gauss_seidel = row(&rows, Order::GaussSeidel, true);
    // With the controller's defaults (the prediction of a held measurement on), under
    // every master: tracking within the goal, a healthy residual below the thresholds
    // and no flag before the fault, fault 1 flagged within 5 samples and isolated, the
    // fault's transient on joint 1 that of the interface page's order within 5 %.
    for r in rows.iter().filter(|r| r.master.controller.is_empty()) {
        let (label, c) = (r.master.label, &r.cost);
        assert!(c.rmse.iter().all(|e| *e < RMSE_BOUND), "{label}: {c:?}");
        for i in 0..3 {
            assert!(
                c.healthy_residual[i] < defaults.torque_threshold[i],
                "{label}: {c:?}"
            );
        }
        assert_eq!(c.flagged_before, [0; 3], "{label}");
        let iso = Isolation::of(&r.trace, 0, onset);
        assert!(iso.holds(5.0 * h + 1e-9), "{label}: {iso:?}");
        let (e, e_gs) = (c.max_error_after[0], gauss_seidel.cost.max_error_after[0]);
        assert!(
            (e - e_gs).abs() <= 0.05 * e_gs,
            "{label}: {e} against {e_gs}"
        );
    }
    // fmpy's zero start (no torque on the first step) shows in the residual of actuator
    // 2 over the first 0.1 s, above what the same clock gives with Ecos's start, and
    // stays below its threshold (no flag: asserted above).
    let start_up = |m: JacobiMaster| {
        row(&rows, Order::Jacobi(m), true)
            .trace
            .max_residuals(0.0, 0.1)
            .0[1]
    };
    let (fmpy, ecos) = (
        start_up(JacobiMaster::FMPY_SSP),
        start_up(JacobiMaster::ECOS),
    );
    assert!(fmpy > ecos, "{fmpy} <= {ecos}");
    // Without the prediction, the reads of a held position: every joint flagged from
    // the first samples on and nearly all the time before the fault, the healthy
    // residual over ten times the thresholds, the tracking worse on joints 1 and 2.
    let held = row(&rows, Order::Jacobi(JacobiMaster::ECOS), false);
    let predicted = row(&rows, Order::Jacobi(JacobiMaster::ECOS), true);
    let c = &held.cost;
    let samples_before = held.trace.time.iter().filter(|t| **t < onset).count();
    for i in 0..3 {
        assert!(c.first_detection[i].is_some_and(|t| t <= 5.0 * h), "{c:?}");
        assert!(c.flagged_before[i] * 10 > 9 * samples_before, "{c:?}");
        assert!(
            c.healthy_residual[i] > 10.0 * defaults.torque_threshold[i],
            "{c:?}"
        );
    }
    for i in 0..2 {
        assert!(c.rmse[i] > predicted.cost.rmse[i], "{c:?}");
    }
}
