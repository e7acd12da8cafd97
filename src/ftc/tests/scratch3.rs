use ftc::*;

struct Toy;
impl NominalModel for Toy {
    fn terms(&self, _q: &Vec3, _qd: &Vec3) -> (Mat3, Vec3) {
        (
            Mat3::from_diagonal(&Vec3::new(2.0, 3.0, 4.0)),
            Vec3::zeros(),
        )
    }
}

fn sim(cfg: ControllerConfig, dtau: Vec3, tend: f64, label: &str) {
    let ctl = Controller::new(cfg).unwrap();
    let dt = 1e-3;
    let w = std::f64::consts::PI / 5.0;
    let mut q = Vec3::zeros();
    let mut qd = Vec3::zeros();
    let mut st = ControllerState::new();
    let n = (tend / dt).round() as usize;
    let mm = Mat3::from_diagonal(&Vec3::new(2.0, 3.0, 4.0));
    let d = mm.lu().solve(&dtau).unwrap();
    let (mut emax, mut rmax, mut femax, mut taumax): (f64, f64, f64, f64) = (0.0, 0.0, 0.0, 0.0);
    let mut last_bad_e = 0.0;
    let mut last_bad_r = 0.0;
    for k in 0..=n {
        let t = k as f64 * dt;
        let r = paper_reference(w, t);
        let out = match ctl.update(&Toy, &st, &Measurement { q, qd }, &r, dt) {
            Ok(o) => o,
            Err(e) => {
                println!("{label}: err {e} at {t}");
                return;
            }
        };
        st = out.1;
        let o = out.0;
        if o.error.amax() > 1e-3 {
            last_bad_e = t;
        }
        if (o.residual - d).amax() > 1e-2 {
            last_bad_r = t;
        }
        if t > tend / 2.0 {
            emax = emax.max(o.error.amax());
            rmax = rmax.max((o.residual - d).amax());
            femax = femax.max((o.fault_estimate - dtau).amax());
            taumax = taumax.max(o.tau.amax());
        }
        let a = mm.lu().solve(&(o.tau + dtau)).unwrap();
        q += qd * dt + a * (0.5 * dt * dt);
        qd += a * dt;
        if !q.iter().all(|x| x.is_finite()) || q.amax() > 1e3 {
            println!("{label}: diverged at {t}");
            return;
        }
    }
    println!("{label}: 2nd half |e|max {emax:.3e}, |H̄-d|max {rmax:.3e}, |MH̄-dτ| {femax:.3e}, τmax {taumax:.3}; e<1e-3 after {last_bad_e}, res<1e-2 after {last_bad_r}");
}

#[test]
fn scratch3() {
    let nftsm = Surface::Nftsm {
        sigma1: 0.8,
        sigma2: 1.0,
        phi: 1.5,
        l: 9.0,
        p: 7.0,
    };
    let stw = ReachingLaw::SuperTwisting { k1: 5.0, k2: 6.0 };
    let dtau = Vec3::new(1.0, -2.0, 3.0);
    for (vn, v) in [
        ("meas", VelocitySource::Measured),
        ("bd", VelocitySource::BackwardDifference),
        (
            "soed555",
            VelocitySource::Soed(Soed {
                lambda1: 5.0,
                lambda2: 5.0,
                lambda3: 5.0,
            }),
        ),
        ("soedL20", VelocitySource::Soed(Soed::levant(20.0))),
        ("soedL100", VelocitySource::Soed(Soed::levant(100.0))),
    ] {
        for tf in [0.0, 0.01, 0.1] {
            for (ln, law) in [
                ("aftc", Law::Aftc),
                ("pftc", Law::Pftc),
                ("ctc", Law::Ctc { kp: 15.0, kv: 10.0 }),
            ] {
                for (rn, reach) in [
                    ("stw", stw),
                    (
                        "cont",
                        ReachingLaw::Continuous {
                            k1: 7.0,
                            k2: 7.0,
                            nu: 0.5,
                        },
                    ),
                    (
                        "sigm",
                        ReachingLaw::Sigmoid {
                            gain: 6.0,
                            b: 1000.0,
                        },
                    ),
                ] {
                    if ln == "ctc" && rn != "stw" {
                        continue;
                    }
                    let cfg = ControllerConfig {
                        law,
                        surface: nftsm,
                        reaching: reach,
                        velocity: v,
                        filter_time: tf,
                        detection: Detection::Torque([1.0; 3]),
                    };
                    sim(cfg, dtau, 20.0, &format!("{vn} tf={tf} {ln} {rn}"));
                }
            }
        }
    }
}
