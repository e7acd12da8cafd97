use ftc::*;
fn sig(t: f64) -> (f64, f64, f64) {
    (
        t.sin() + 0.5 * (2.0 * t).sin(),
        t.cos() + (2.0 * t).cos(),
        -t.sin() - 2.0 * (2.0 * t).sin(),
    )
}
#[test]
fn scratch2() {
    let dt = 1e-3;
    for c in [6.0, 20.0] {
        let soed = Soed::levant(c);
        for q in [1e-6, 1e-5, 1e-4, 1e-3] {
            let mut st = Soed::start(&Vec3::repeat(0.0));
            let mut sq = st;
            let n = 20000;
            let (mut d1, mut d2): (f64, f64) = (0.0, 0.0);
            for k in 1..=n {
                let t = k as f64 * dt;
                let x = sig(t).0;
                st = soed.advance(&st, &Vec3::repeat(x), dt);
                sq = soed.advance(&sq, &Vec3::repeat((x / q).round() * q), dt);
                if t > 5.0 {
                    d1 = d1.max((st.z1[0] - sq.z1[0]).abs());
                    d2 = d2.max((st.z2[0] - sq.z2[0]).abs());
                }
            }
            let eps: f64 = q / 2.0;
            println!(
                "C={c} q={q}: d1 {d1:e} ({:.2} C^1/3 eps^2/3) d2 {d2:e} ({:.2} C^2/3 eps^1/3)",
                d1 / (c.cbrt() * eps.powf(2.0 / 3.0)),
                d2 / (c.powf(2.0 / 3.0) * eps.cbrt())
            );
        }
    }
    // STW
    for (k1, k2) in [(5.0, 6.0), (8.0, 6.0)] {
        let law = ReachingLaw::SuperTwisting { k1, k2 };
        let d = |t: f64| 0.8 * (1.25 * t).sin(); // |d'| <= 1
        let mut s = Vec3::repeat(1.0);
        let mut z = Vec3::zeros();
        let mut sprev = s;
        let mut last_big = 0.0;
        let mut tail: f64 = 0.0;
        for k in 0..20000 {
            let t = k as f64 * dt;
            // z update with previous s, as the controller
            if k > 0 {
                z += law.z_rate(&sprev) * dt;
            }
            let v = law.accel(&s, &z);
            sprev = s;
            s = s + (-v + Vec3::repeat(d(t))) * dt;
            if s[0].abs() >= 1e-4 {
                last_big = t;
            }
            if t > 10.0 {
                tail = tail.max(s[0].abs());
            }
        }
        println!("K1={k1} K2={k2}: |s|<1e-4 after {last_big}, tail max {tail:e}");
    }
}
