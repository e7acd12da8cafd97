//! The FMI 3.0 tax: the paper's 30 s closed loop (h = 1 ms, the default AFTC with the
//! super-twisting law, fault paper1) run
//!
//! - (a) by the models' Rust code with no FMI in between (`run_direct_summary`),
//! - (b) through the FMI 2.0 FMUs' C ABI (`run_fmus_summary`), and
//! - (c) through the FMI 3.0 FMUs' C ABI (`run_fmus3_summary`: fmi3GetFloat64 of the
//!   arrays q and qd, fmi3SetFloat64, fmi3GetBoolean, fmi3DoStep),
//!
//! interleaved (a, b, c, a, b, c, ...) in one process, as fmi_tax.rs measures (b)/(a);
//! prints the medians of (b)/(a) and (c)/(a) over the repetitions (goal <= 1.10) and
//! (c)/(b). All three give the same summary, checked first.
//!
//! `--against DIR` adds (d) and (e): the FMI 3.0 and FMI 2.0 loops on the FMUs of DIR
//! (a copy of `target/fmu` made before a change, the FMI 3.0 ones in DIR/fmi3), in
//! the same interleaved run, so that a change of the layer is measured side by side
//! with what it replaces. `--instructions direct|fmi2|fmi3 STOP [DIR]` is one lean
//! run for callgrind ([`common::instructions`]).
//!
//! ```text
//! cargo bench -p study --bench fmi3_tax [-- --reps N] [--against DIR]
//! bash scripts/bench_callgrind_fmi3.sh     # the same ratios in instructions (valgrind)
//! ```

mod common;

use common::{machine, median, packaged, timed};
use cosim::closed_loop::{run_direct_summary, run_fmus_summary};
use cosim::closed_loop3::run_fmus3_summary;
use fmi2_host::Fmu;
use fmi3_host::Fmu3;

fn main() {
    let Some(common::TaxRun {
        args,
        reps,
        scenario,
        plant,
        ctrl,
    }) = common::tax_setup()
    else {
        return;
    };
    let (_, (plant3, ctrl3)) = packaged(None);
    let against = common::dir_arg(&args, "--against").map(|d| (packaged(Some(&d)), d));
    let direct = || run_direct_summary(&scenario).expect("direct loop");
    let fmi2 = || run_fmus_summary(&plant, &ctrl, &scenario).expect("FMI 2.0 loop");
    let fmi3 = || run_fmus3_summary(&plant3, &ctrl3, &scenario).expect("FMI 3.0 loop");
    let before3 = |(p, c): &(Fmu3, Fmu3)| run_fmus3_summary(p, c, &scenario).expect("(d) loop");
    let before2 = |(p, c): &(Fmu, Fmu)| run_fmus_summary(p, c, &scenario).expect("(e) loop");
    let (a, b, c) = (direct(), fmi2(), fmi3());
    assert!(a.stopped.is_none(), "{:?}", a.stopped);
    assert_eq!(a, b, "the FMI 2.0 loop differs from the direct loop");
    assert_eq!(a, c, "the FMI 3.0 loop differs from the direct loop");
    if let Some(((fmus2, fmus3), dir)) = &against {
        assert_eq!(
            a,
            before3(fmus3),
            "the FMI 3.0 loop on {} differs",
            dir.display()
        );
        assert_eq!(
            a,
            before2(fmus2),
            "the FMI 2.0 loop on {} differs",
            dir.display()
        );
    }

    let (mut ta, mut tb, mut tc) = (Vec::new(), Vec::new(), Vec::new());
    let (mut td, mut te) = (Vec::new(), Vec::new());
    for _ in 0..reps {
        ta.push(timed(direct).1);
        tb.push(timed(fmi2).1);
        tc.push(timed(fmi3).1);
        if let Some(((fmus2, fmus3), _)) = &against {
            td.push(timed(|| before3(fmus3)).1);
            te.push(timed(|| before2(fmus2)).1);
        }
    }
    let ratio =
        |x: &[f64], y: &[f64]| -> Vec<f64> { x.iter().zip(y).map(|(x, y)| y / x).collect() };
    let (rb, rc, rcb) = (ratio(&ta, &tb), ratio(&ta, &tc), ratio(&tb, &tc));
    let (rd, rcd) = (ratio(&ta, &td), ratio(&td, &tc));
    let (re, rbe) = (ratio(&ta, &te), ratio(&te, &tb));
    let steps = scenario.steps() as f64;
    println!("{}", machine());
    println!(
        "closed loop: {} s at h = {} s ({} steps), AFTC super-twisting defaults, fault paper1; {reps} interleaved repetitions",
        scenario.stop_time,
        scenario.step,
        scenario.steps()
    );
    println!("{:<44} {:>10} {:>10}", "run", "median s", "us/step");
    for (name, t) in [
        ("(a) run_direct_summary (Rust, no FMI)", &ta),
        ("(b) run_fmus_summary (FMI 2.0, C ABI)", &tb),
        ("(c) run_fmus3_summary (FMI 3.0, C ABI)", &tc),
        ("(d) run_fmus3_summary on --against DIR", &td),
        ("(e) run_fmus_summary on --against DIR", &te),
    ] {
        if t.is_empty() {
            continue;
        }
        let m = median(t);
        println!("{name:<44} {m:>10.4} {:>10.3}", m / steps * 1e6);
    }
    let verdict = |r: f64| if r <= 1.10 { "met" } else { "NOT met" };
    let mut taxes = vec![("FMI 2.0 tax (b)/(a)", &rb), ("FMI 3.0 tax (c)/(a)", &rc)];
    if let Some((_, dir)) = &against {
        println!(
            "(d), (e): the FMI 3.0 and FMI 2.0 FMUs of {}",
            dir.display()
        );
        taxes.push(("FMI 3.0 tax of (d), (d)/(a)", &rd));
        taxes.push(("FMI 2.0 tax of (e), (e)/(a)", &re));
    }
    for (name, r) in taxes {
        let m = median(r);
        println!(
            "{name}: median {m:.3} (min {:.3}, max {:.3}) over {reps} triples; goal <= 1.10: {}",
            common::min(r),
            common::max(r),
            verdict(m)
        );
    }
    println!(
        "FMI 3.0 / FMI 2.0 (c)/(b): median {:.3} (min {:.3}, max {:.3})",
        median(&rcb),
        common::min(&rcb),
        common::max(&rcb)
    );
    if against.is_some() {
        for (name, r) in [("FMI 3.0, (c)/(d)", &rcd), ("FMI 2.0, (b)/(e)", &rbe)] {
            println!(
                "this build against DIR, {name}: median {:.3} (min {:.3}, max {:.3})",
                median(r),
                common::min(r),
                common::max(r)
            );
        }
    }
}
