//! Eight instances of each FMU stepped at the same time from eight threads (each
//! thread its own instances of the one loaded `Fmu`, with its own parameters) give
//! exactly the results of the same runs done one after another: no global mutable
//! state in the layer or the models, nothing shared between instances.

use conformance::adversary::{LegalCalls, Target};
use fmu_build::{FmuSpec, AFTC, PUMA560};
use std::sync::Barrier;

use compliance::support::load;

const THREADS: usize = 8;
const STEPS: usize = 1_500;

/// Parameters of run `k`: different for every thread.
fn parameters(spec: &FmuSpec, k: usize) -> Vec<(&'static str, f64)> {
    conformance::adversary::Target::run_parameters(spec.model_identifier(), k)
}

#[test]
fn eight_threads_give_the_sequential_results() {
    let fmus = [load(&PUMA560), load(&AFTC)];
    let specs = [PUMA560, AFTC];
    let targets: Vec<Target<'_>> = fmus
        .iter()
        .zip(&specs)
        .map(|(f, s)| Target::new(&f.functions, s, f.resource_uri()))
        .collect();

    // One after another.
    let sequential: Vec<Vec<Vec<u64>>> = targets
        .iter()
        .zip(&specs)
        .map(|(t, s)| {
            (0..THREADS)
                .map(|k| t.run(&parameters(s, k), STEPS).unwrap())
                .collect()
        })
        .collect();
    for runs in &sequential {
        for k in 1..THREADS {
            assert_ne!(
                runs[k], runs[0],
                "the parameters of run {k} make a difference"
            );
        }
    }

    // At the same time: every thread steps one instance of each FMU, all threads
    // released together.
    let barrier = Barrier::new(THREADS);
    let parallel: Vec<[Vec<u64>; 2]> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..THREADS)
            .map(|k| {
                let (targets, specs, barrier) = (&targets, &specs, &barrier);
                scope.spawn(move || {
                    barrier.wait();
                    let mut out: [Vec<u64>; 2] = Default::default();
                    // Interleave the two FMUs inside the thread too.
                    let order = if k % 2 == 0 { [0, 1] } else { [1, 0] };
                    for i in order {
                        out[i] = targets[i].run(&parameters(&specs[i], k), STEPS).unwrap();
                    }
                    out
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (k, runs) in parallel.iter().enumerate() {
        for i in 0..2 {
            assert!(
                runs[i] == sequential[i][k],
                "{} run {k}: the threaded run differs from the sequential one",
                specs[i].model_identifier()
            );
        }
    }
    println!(
        "threads: {THREADS} threads x 2 FMUs x {STEPS} steps, bit-identical to the sequential runs"
    );
}

/// Instances alive at once and stepped in lockstep, three per thread (with the
/// parameters of runs k, k+1, k+2) in eight threads: each instance's trace is that
/// of its run alone.
#[test]
fn lockstep_instances_in_eight_threads() {
    const N: usize = 400;
    for spec in [PUMA560, AFTC] {
        let fmu = load(&spec);
        let target = Target::new(&fmu.functions, &spec, fmu.resource_uri());
        let expected: Vec<Vec<u64>> = (0..THREADS)
            .map(|k| target.run(&parameters(&spec, k), N).unwrap())
            .collect();
        let barrier = Barrier::new(THREADS);
        std::thread::scope(|scope| {
            for k in 0..THREADS {
                let (fmu, target, expected, barrier) = (&fmu, &target, &expected, &barrier);
                scope.spawn(move || {
                    let runs: Vec<usize> = (0..3).map(|j| (k + j) % THREADS).collect();
                    let mut instances: Vec<_> = runs
                        .iter()
                        .map(|&r| {
                            let mut inst = fmu.instantiate(&format!("t{k} r{r}"), false).unwrap();
                            for (name, x) in parameters(&spec, r) {
                                inst.set_by_name(name, &x.to_string()).unwrap();
                            }
                            inst.setup_experiment(0.0, None).unwrap();
                            inst.enter_initialization_mode().unwrap();
                            inst.exit_initialization_mode().unwrap();
                            inst
                        })
                        .collect();
                    barrier.wait();
                    let mut traces = vec![Vec::new(); runs.len()];
                    for step in 0..N {
                        for (inst, trace) in instances.iter_mut().zip(&mut traces) {
                            // SAFETY: a live instance of this FMU.
                            let y = unsafe { target.drive(inst.component, step as f64 * 1e-3, 1) }
                                .unwrap();
                            trace.extend(y);
                        }
                    }
                    for (j, r) in runs.iter().enumerate() {
                        assert!(
                            traces[j] == expected[*r],
                            "{} thread {k}: the instance of run {r} differs from run {r} alone",
                            spec.model_identifier()
                        );
                    }
                });
            }
        });
    }
}
