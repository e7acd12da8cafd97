use ftc::*;

fn sig(t: f64) -> (f64, f64, f64) {
    (
        t.sin() + 0.5 * (2.0 * t).sin(),
        t.cos() + (2.0 * t).cos(),
        -t.sin() - 2.0 * (2.0 * t).sin(),
    )
}

fn run(soed: Soed, quant: f64, f: &dyn Fn(f64) -> (f64, f64, f64), tend: f64) {
    let dt = 1e-3;
    let n = (tend / dt) as usize;
    let qz = |x: f64| {
        if quant > 0.0 {
            (x / quant).round() * quant
        } else {
            x
        }
    };
    let mut st = Soed::start(&Vec3::repeat(qz(f(0.0).0)));
    let mut e1 = vec![0.0; n + 1];
    let mut e2 = vec![0.0; n + 1];
    for k in 1..=n {
        let t = k as f64 * dt;
        let (x, xd, xdd) = f(t);
        st = soed.advance(&st, &Vec3::repeat(qz(x)), dt);
        e1[k] = (st.z1[0] - xd).abs();
        e2[k] = (st.z2[0] - xdd).abs();
    }
    // for several tolerances, the time after which error stays below
    for (name, e) in [("z1", &e1), ("z2", &e2)] {
        let mut line = format!("{name}:");
        for tol in [1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 3e-5, 1e-5] {
            let last = e.iter().rposition(|&v| v >= tol);
            let tc = match last {
                Some(i) => (i + 1) as f64 * dt,
                None => 0.0,
            };
            line += &format!(" <{tol:e} after {tc:.3};");
        }
        println!("{line}");
        let tail_max = e[n / 2..].iter().cloned().fold(0.0, f64::max);
        println!("  {name} max over second half: {tail_max:e}");
    }
}

#[test]
fn scratch() {
    for c in [6.0, 10.0, 20.0] {
        for qn in [0.0, 1e-5, 1e-4] {
            println!("C={c} quant={qn}");
            run(Soed::levant(c), qn, &sig, 20.0);
        }
    }
    let p5 = Soed {
        lambda1: 5.0,
        lambda2: 5.0,
        lambda3: 5.0,
    };
    let w = std::f64::consts::PI / 5.0;
    let slow = move |t: f64| {
        (
            (w * t).cos() - 1.0,
            -w * (w * t).sin(),
            -w * w * (w * t).cos(),
        )
    };
    for qn in [0.0, 1e-5] {
        println!("555 slow quant={qn}");
        run(p5, qn, &slow, 40.0);
        println!("levant(0.3) slow quant={qn}");
        run(Soed::levant(0.3), qn, &slow, 40.0);
    }
    println!("555 on sig");
    run(p5, 0.0, &sig, 20.0);
}
