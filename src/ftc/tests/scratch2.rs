use ftc::*;
fn sig(t: f64) -> (f64, f64, f64) {
    (t.sin() + 0.5 * (2.0 * t).sin(), t.cos() + (2.0 * t).cos(), -t.sin() - 2.0 * (2.0 * t).sin())
}
#[test]
fn scratch2() {
    let dt = 1e-3;
    for c in [6.0, 20.0] {
    let soed = Soed::levant(c);
    let mut st = Soed::start(&Vec3::repeat(0.0));
    let n = 20000;
    let mut hist = vec![];
    for k in 1..=n { let t = k as f64 * dt; st = soed.advance(&st, &Vec3::repeat(sig(t).0), dt); hist.push((t, st)); }
    for off in [-2.0, -1.5, -1.0, -0.5, 0.0, 0.5, 1.0, 1.5, 2.0] {
        let mut m0: f64 = 0.0; let mut m1: f64 = 0.0; let mut m2: f64 = 0.0;
        for (t, s) in &hist[10000..] { let (x, xd, xdd) = sig(t + off * dt); m0 = m0.max((s.z0[0]-x).abs()); m1 = m1.max((s.z1[0]-xd).abs()); m2 = m2.max((s.z2[0]-xdd).abs()); }
        println!("C={c} off={off}: z0 {m0:e} z1 {m1:e} z2 {m2:e}");
    }}
}
