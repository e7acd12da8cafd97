//! Long runs for memory checks (`scripts/memcheck.sh`, `src/conformance/tests/soak.rs`):
//! many instance lifecycles of each packaged FMU, then one long closed loop, with
//! the resident set size sampled from /proc/self/statm along the way.
//!
//! `soak [--cycles N] [--loop-steps M] [--max-growth-kib K]`
//!
//! - `--cycles N` (1000): N times, for each FMU: instantiate, set up, initialize,
//!   100 steps of 1 ms with changing inputs, read the outputs, terminate, free;
//! - `--loop-steps M` (600000, 10 minutes of simulated time): the closed loop of
//!   Puma560 and Aftc with the paper's defaults, one control update per 1 ms step;
//! - `--max-growth-kib K` (2048): fail (exit 1) if the RSS grew by more than K KiB
//!   after the first tenth of the cycles, or after the first tenth of the loop.
//!
//! Prints `name kib` lines: the RSS at each checkpoint.

use conformance::adversary::Target;
use conformance::tools::{lifecycle, rss_kib, ToolError};
use fmi2_host::Fmu;
use std::process::ExitCode;

/// Long runs of the packaged FMUs for memory checks.
#[derive(clap::Parser)]
#[command(name = "soak")]
struct Cli {
    /// Instance lifecycles of each FMU
    #[arg(long, value_name = "N", default_value_t = 1000)]
    cycles: u64,
    /// Steps of 1 ms of the closed loop
    #[arg(long, value_name = "M", default_value_t = 600_000)]
    loop_steps: u64,
    /// Fail if the RSS grew by more than K KiB after the first tenth
    #[arg(long, value_name = "K", default_value_t = 2048)]
    max_growth_kib: u64,
}

fn closed_loop(
    plant: &Fmu,
    ctrl: &Fmu,
    steps: u64,
    checkpoint: &mut dyn FnMut(u64),
) -> Result<(), ToolError> {
    let mut p = plant.instantiate("plant", false)?;
    let mut c = ctrl.instantiate("controller", false)?;
    let stop = steps as f64 * 1e-3;
    for inst in [&mut p, &mut c] {
        inst.setup_experiment(0.0, Some(stop))?;
        inst.enter_initialization_mode()?;
    }
    // On the reference at t = 0: qd0 = qd_ref(0) = (0, -omega, 0).
    p.set_by_name("qd0[2]", &(-std::f64::consts::PI / 5.0).to_string())?;
    for inst in [&mut p, &mut c] {
        inst.exit_initialization_mode()?;
    }
    let vr3 = |f: &Fmu, n: &str| f.info.vr3(n).map_err(ToolError::from);
    let (p_q, p_qd, p_tau) = (vr3(plant, "q")?, vr3(plant, "qd")?, vr3(plant, "tau")?);
    let (c_q, c_qd, c_tau) = (vr3(ctrl, "q")?, vr3(ctrl, "qd")?, vr3(ctrl, "tau")?);
    let (mut q, mut qd, mut tau) = ([0.0f64; 3], [0.0f64; 3], [0.0f64; 3]);
    for k in 0..steps {
        let t = k as f64 * 1e-3;
        p.get_real(&p_q, &mut q)?;
        p.get_real(&p_qd, &mut qd)?;
        c.set_real(&c_q, &q)?;
        c.set_real(&c_qd, &qd)?;
        c.get_real(&c_tau, &mut tau)?;
        p.set_real(&p_tau, &tau)?;
        c.do_step(t, 1e-3)?;
        p.do_step(t, 1e-3)?;
        checkpoint(k + 1);
    }
    if !q.iter().all(|x| x.is_finite() && x.abs() < 10.0) {
        return Err(ToolError::Failed(format!(
            "the loop left the reference: q = {q:?}"
        )));
    }
    p.terminate()?;
    c.terminate()?;
    Ok(())
}

fn run() -> Result<bool, ToolError> {
    let Cli {
        cycles,
        loop_steps,
        max_growth_kib: max_growth,
    } = <Cli as clap::Parser>::parse();
    let plant = Fmu::load(&fmu_build::fmu_path(&fmu_build::PUMA560))?;
    let ctrl = Fmu::load(&fmu_build::fmu_path(&fmu_build::AFTC))?;
    let targets = [
        Target::new(&plant.functions, &fmu_build::PUMA560, plant.resource_uri()),
        Target::new(&ctrl.functions, &fmu_build::AFTC, ctrl.resource_uri()),
    ];
    let fmus = [&plant, &ctrl];
    println!("start {}", rss_kib());
    let mut ok = true;
    let warm = (cycles / 10).max(1);
    let mut after_warmup = 0;
    for k in 0..cycles {
        for (fmu, target) in fmus.iter().zip(&targets) {
            lifecycle(fmu, target, &format!("cycle {k}"), |_| Ok(()))?;
        }
        if k + 1 == warm {
            after_warmup = rss_kib();
            println!("cycles_warm {after_warmup}");
        }
    }
    let after_cycles = rss_kib();
    println!("cycles_end {after_cycles}");
    if cycles > 0 && after_cycles > after_warmup + max_growth {
        eprintln!(
            "soak: RSS grew by {} KiB over the cycles",
            after_cycles - after_warmup
        );
        ok = false;
    }
    let warm_steps = (loop_steps / 10).max(1);
    let mut loop_warm = 0;
    closed_loop(&plant, &ctrl, loop_steps, &mut |k| {
        if k == warm_steps {
            loop_warm = rss_kib();
        }
    })?;
    let loop_end = rss_kib();
    if loop_steps > 0 {
        println!("loop_warm {loop_warm}");
        println!("loop_end {loop_end}");
        if loop_end > loop_warm + max_growth {
            eprintln!(
                "soak: RSS grew by {} KiB over the loop",
                loop_end - loop_warm
            );
            ok = false;
        }
    }
    println!("cycles {cycles} loop_steps {loop_steps}");
    Ok(ok)
}

fn main() -> ExitCode {
    conformance::tools::exit_code("soak", run())
}
