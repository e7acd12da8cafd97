//! The control update with quantized angles against the ideal one (criterion), side by
//! side in one run: `ftc::Controller::update` in the default AFTC configuration of
//! Aftc.fmu, with `q_resolution` = 0 and with a 16-bit encoder's quantum (the angles
//! rounded to it), both in their steady regime on the paper's trajectory. Prints the
//! ratio (the goal: at most 1.5).
//!
//! ```text
//! cargo bench -p study --bench quantized_update
//! ```

mod common;

use criterion::Criterion;
use fmi2_export::{fmi_export::Description, Model};
use fmu_models::AftcFmu;
use ftc::{paper_reference, Controller, ControllerConfig, ControllerState, Measurement};
use puma560::Vec3;
use std::hint::black_box;

fn nominal(q: &Vec3, qd: &Vec3) -> (puma560::Mat3, Vec3) {
    let rb = puma560::rigid_body(q, qd);
    (rb.m, rb.v + rb.g)
}

/// A controller of `config` after 200 samples along the reference from t = 12 s, and
/// the measurement and reference of the next sample.
fn steady(config: ControllerConfig) -> (Controller, ControllerState, Measurement, ftc::Reference) {
    let omega = std::f64::consts::PI / 5.0;
    let (t, dt) = (12.0, 1e-3);
    let controller = Controller::new(config).expect("valid configuration");
    let quantum = config.q_resolution;
    let meas_at = |k: usize| {
        let r = paper_reference(omega, t + k as f64 * dt);
        let q = r.q + Vec3::new(1e-4, -2e-4, 3e-4);
        Measurement {
            q: if quantum > 0.0 {
                q.map(|x| (x / quantum).round() * quantum)
            } else {
                q
            },
            qd: r.qd,
        }
    };
    let mut st = ControllerState::new();
    for k in 0..200 {
        let reference = paper_reference(omega, t + k as f64 * dt);
        st = controller
            .update(&nominal, &st, &meas_at(k), &reference, dt)
            .expect("update")
            .1;
    }
    (
        controller,
        st,
        meas_at(200),
        paper_reference(omega, t + 0.2),
    )
}

fn main() {
    println!("{}", common::machine());
    let dir = fmu_build::target_dir().join("criterion");
    let mut c = Criterion::default()
        .output_directory(&dir)
        .configure_from_args();
    let values = Description::new(AftcFmu::definition())
        .expect("valid definition")
        .start_values;
    let ideal = fmu_models::aftc::configuration(&values).expect("default configuration");
    let encoder = ControllerConfig {
        q_resolution: study::conditions::ENCODER_16_BIT,
        ..ideal
    };
    let mut g = c.benchmark_group("quantized_update");
    for (id, config) in [("ideal", ideal), ("encoder_16_bit", encoder)] {
        let (controller, st, meas, reference) = steady(config);
        g.bench_function(id, |b| {
            b.iter(|| {
                controller.update(
                    &nominal,
                    black_box(&st),
                    black_box(&meas),
                    black_box(&reference),
                    black_box(1e-3),
                )
            })
        });
    }
    g.finish();
    c.final_summary();
    let ns = |id: &str| common::criterion_median_ns(&dir, "quantized_update", id);
    if let (Some(a), Some(b)) = (ns("ideal"), ns("encoder_16_bit")) {
        println!("\n{}", common::machine());
        println!("control update, q_resolution = 0:        {a:>8.1} ns");
        println!("control update, 16-bit encoder:          {b:>8.1} ns");
        println!("ratio (goal <= 1.5):                     {:>8.3}", b / a);
    }
}
