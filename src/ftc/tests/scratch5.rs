use ftc::*;
#[test]
fn scratch5() {
    let dt = 1e-3;
    for (name, soed) in [
        (
            "555",
            Soed {
                lambda1: 5.0,
                lambda2: 5.0,
                lambda3: 5.0,
            },
        ),
        ("L100", Soed::levant(100.0)),
        ("L1000", Soed::levant(1000.0)),
        ("L10000", Soed::levant(10000.0)),
    ] {
        let mut st = Soed::start(&Vec3::zeros());
        let mut t_in: Option<f64> = None;
        let mut t_stay = 0.0;
        let mut z2_50 = 0.0;
        let mut z1_50 = 0.0;
        for k in 1..=3000 {
            let t = k as f64 * dt;
            let x = 2.0 * t * t;
            st = soed.advance(&st, &Vec3::repeat(x), dt);
            if k == 50 {
                z2_50 = st.z2[0];
                z1_50 = st.z1[0];
            }
            let ok = (st.z2[0] - 4.0).abs() < 0.4 && (st.z1[0] - 4.0 * t).abs() < 0.04;
            if ok && t_in.is_none() {
                t_in = Some(t);
            }
            if !ok {
                t_stay = t;
            }
        }
        println!("{name}: z2(50ms)={z2_50:.3} z1(50ms)={z1_50:.4} (true 0.2), first within 10%: {t_in:?}, stays after {t_stay}");
    }
}
