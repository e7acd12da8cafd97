use ftc::*;
#[test]
fn scratch4() {
    let w = std::f64::consts::PI / 5.0;
    let mm = Mat3::from_diagonal(&Vec3::new(2.0, 3.0, 4.0));
    let toy = move |_q: &Vec3, _qd: &Vec3| (mm, Vec3::zeros());
    for (name, soed) in [
        (
            "555",
            Soed {
                lambda1: 5.0,
                lambda2: 5.0,
                lambda3: 5.0,
            },
        ),
        ("L20", Soed::levant(20.0)),
        ("L1000", Soed::levant(1000.0)),
    ] {
        for tf in [0.0, 0.05] {
            let cfg = ControllerConfig {
                law: if std::env::var("PF").is_ok() {
                    Law::Pftc
                } else {
                    Law::Aftc
                },
                surface: Surface::Nftsm {
                    sigma1: 0.8,
                    sigma2: 1.0,
                    phi: 1.5,
                    l: 9.0,
                    p: 7.0,
                },
                reaching: if std::env::var("CONT").is_ok() {
                    ReachingLaw::Continuous {
                        k1: 7.0,
                        k2: 7.0,
                        nu: 0.5,
                    }
                } else {
                    ReachingLaw::SuperTwisting { k1: 5.0, k2: 6.0 }
                },
                velocity: VelocitySource::Soed(soed),
                filter_time: tf,
                detection: Detection::Torque([1.0; 3]),
            };
            let ctl = Controller::new(cfg).unwrap();
            let dt = 1e-3;
            let r0 = paper_reference(w, 0.0);
            let mut q = r0.q;
            let mut qd = r0.qd;
            let mut st = ControllerState::new();
            st.estimator = Some(EstimatorState::Soed(SoedState {
                z0: r0.q,
                z1: r0.qd,
                z2: r0.qdd,
            }));
            let mut msg = String::from("ok");
            let mut emax: f64 = 0.0;
            for k in 1..=20000 {
                let t = k as f64 * dt;
                let r = paper_reference(w, t);
                let (o, s2) = ctl
                    .update(&toy, &st, &Measurement { q, qd }, &r, dt)
                    .unwrap();
                st = s2;
                emax = emax.max(o.error.amax());
                let a = mm.lu().solve(&o.tau).unwrap();
                q += qd * dt + a * (0.5 * dt * dt);
                qd += a * dt;
                if q.amax() > 1e3 {
                    msg = format!("diverged at {t}");
                    break;
                }
                if k % 2000 == 0 {
                    print!(" t={t} e={:.1e}", o.error.amax());
                }
            }
            println!("\n{name} tf={tf}: {msg} emax {emax:e}");
        }
    }
}
