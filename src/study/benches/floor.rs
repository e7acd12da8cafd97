//! The physics floor (criterion): one forward-dynamics evaluation
//! (`puma560::Plant::acceleration`), one RK4 substep (`Plant::step` with
//! h = max_step = 1 ms) and one control update (`ftc::Controller::update`, the
//! default AFTC configuration of Aftc.fmu with the nominal rigid-body model). After
//! criterion, prints them as ratios to one forward-dynamics evaluation and their sum,
//! the floor of one closed-loop step (outputs + RK4 substep + control update).
//!
//! ```text
//! cargo bench -p study --bench floor
//! ```

mod common;

use criterion::Criterion;
use ftc::paper_reference;
use puma560::{FaultScenario, Plant, State, Vec3};
use std::hint::black_box;

fn main() {
    println!("{}", common::machine());
    let dir = fmu_build::target_dir().join("criterion");
    let mut c = Criterion::default()
        .output_directory(&dir)
        .configure_from_args();

    // A state on the paper's trajectory after the fault of paper1 (t = 12 s).
    let t = 12.0;
    let omega = std::f64::consts::PI / 5.0;
    let plant = Plant::new(true, FaultScenario::Paper1);
    let r = paper_reference(omega, t);
    let state = State::new(r.q + Vec3::new(1e-4, -2e-4, 3e-4), r.qd);
    let tau = Vec3::new(12.0, -60.0, 8.0);

    // A controller in its steady regime: 200 samples along the reference first.
    let steady = common::steady(common::default_config());

    let mut g = c.benchmark_group("floor");
    g.bench_function("acceleration", |b| {
        b.iter(|| plant.acceleration(black_box(t), black_box(&state), black_box(&tau)))
    });
    g.bench_function("rk4_substep", |b| {
        b.iter(|| {
            plant.step(
                black_box(t),
                black_box(&state),
                black_box(&tau),
                black_box(1e-3),
                black_box(1e-3),
            )
        })
    });
    g.bench_function("controller_update", |b| {
        b.iter(|| {
            steady.controller.update(
                &common::nominal,
                black_box(&steady.state),
                black_box(&steady.meas),
                black_box(&steady.reference),
                black_box(steady.dt),
            )
        })
    });
    g.finish();
    c.final_summary();

    let ns = |id: &str| common::criterion_median_ns(&dir, "floor", id);
    if let (Some(a), Some(s), Some(u)) = (
        ns("acceleration"),
        ns("rk4_substep"),
        ns("controller_update"),
    ) {
        let floor = a + s + u;
        println!("\n{}", common::machine());
        println!("{:<52} {:>10} {:>14}", "", "median ns", "/ acceleration");
        for (name, x) in [
            ("one forward dynamics (Plant::acceleration)", a),
            ("one RK4 substep (Plant::step, h = max_step)", s),
            ("one control update (Controller::update, AFTC)", u),
            ("floor of one closed-loop step (sum of the three)", floor),
        ] {
            println!("{name:<52} {x:>10.1} {:>14.2}", x / a);
        }
        println!(
            "floor of the 30 s loop at 1 ms: {:.4} s ({:.0} x real time)",
            floor * 30_000.0 * 1e-9,
            1e9 / (floor * 1000.0)
        );
    }
}
