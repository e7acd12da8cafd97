//! The controller's parameters the evaluation needs, read back from the Aftc FMU,
//! and the velocity estimate recovered from its outputs.

use crate::Error;
use cosim::closed_loop::Parameters;
use fmi2_host::Fmu;

/// Declares [`ControllerSettings`] with the real scalars the evaluation reads, each
/// field named as the FMU's variable it is read from, so that the list is written once.
macro_rules! controller_settings_with_scalars {
    ($($name:ident),* $(,)?) => {
        /// Controller parameters the evaluation needs, read back from an `Aftc` instance
        /// (with the study's common parameters applied) through fmi2GetReal.
        #[derive(Clone, Debug, Default)]
        pub struct ControllerSettings {
            $(
                #[doc = concat!("The controller's `", stringify!($name), "`.")]
                pub $name: f64,
            )*
            /// `threshold[i]` (rad/s2), the paper's (30).
            pub threshold: [f64; 3],
            /// `torque_threshold[i]` (N.m).
            pub torque_threshold: [f64; 3],
            /// `detection` item.
            pub detection: String,
        }

        impl ControllerSettings {
            /// Reads every real scalar by its name with `get`, in the order declared.
            fn read_scalars(
                &mut self,
                mut get: impl FnMut(&str) -> Result<f64, Error>,
            ) -> Result<(), Error> {
                $(self.$name = get(stringify!($name))?;)*
                Ok(())
            }
        }
    };
}

controller_settings_with_scalars!(
    omega, sigma1, sigma2, phi, l, p, ntsm_k, ntsm_a, ftsm_k1, ftsm_a1, ftsm_k2, ftsm_a2,
);

/// Reads the parameters the evaluation needs back from an `Aftc` instance with
/// `parameters` applied (initialized, as a master would, then fmi2GetReal).
pub fn controller_settings(
    ctrl: &Fmu,
    parameters: &Parameters,
) -> Result<ControllerSettings, Error> {
    let mut inst = ctrl.instantiate("settings", false)?;
    for (n, v) in parameters {
        inst.set_by_name(n, v)?;
    }
    inst.setup_experiment(0.0, None)?;
    inst.enter_initialization_mode()?;
    inst.exit_initialization_mode()?;
    let info = &ctrl.info;
    let mut get = |name: &str| -> Result<f64, Error> {
        let mut v = [0.0];
        inst.get_real(&[info.vr(name)?], &mut v)?;
        Ok(v[0])
    };
    let mut s = ControllerSettings::default();
    s.read_scalars(&mut get)?;
    for i in 0..3 {
        s.threshold[i] = get(&format!("threshold[{}]", i + 1))?;
        s.torque_threshold[i] = get(&format!("torque_threshold[{}]", i + 1))?;
    }
    let mut d = [0];
    inst.get_integer(&[info.vr("detection")?], &mut d)?;
    let ty = info
        .variable("detection")?
        .declared_type
        .clone()
        .unwrap_or_default();
    s.detection = info
        .enumerations
        .get(&ty)
        .and_then(|items| {
            items
                .iter()
                .find(|(_, v)| **v == d[0])
                .map(|(k, _)| k.clone())
        })
        .unwrap_or_else(|| d[0].to_string());
    let _ = inst.terminate();
    Ok(s)
}

fn sig_pow(x: f64, a: f64) -> f64 {
    x.abs().powf(a) * x.signum()
}

impl ControllerSettings {
    /// The reference velocity of the paper trajectory at `t` (the derivative of
    /// `q_ref = (cos ωt - 1, cos(ωt + π/2), sin(ωt + π/2) - 1)`).
    pub fn qd_ref(&self, t: f64) -> [f64; 3] {
        let w = self.omega;
        let (s, c) = (w * t).sin_cos();
        [-w * s, -w * c, -w * s]
    }

    /// The controller's velocity estimate, recovered from its outputs: the error
    /// rate ė solved from the sliding variable s(e, ė) of the surface, plus qd_ref.
    /// The Aftc FMU has no velocity-estimate output; s is a strictly monotone
    /// function of ė for each surface, so ė is determined by `sliding` and `error`.
    pub fn velocity_estimate(&self, surface: &str, t: f64, e: [f64; 3], s: [f64; 3]) -> [f64; 3] {
        let r = self.qd_ref(t);
        let mut out = [0.0; 3];
        for i in 0..3 {
            let ed = match surface {
                "NTSM" => sig_pow((s[i] - e[i]) / self.ntsm_k, 1.0 / self.ntsm_a),
                "FTSM" => {
                    s[i] - self.ftsm_k1 * sig_pow(e[i], self.ftsm_a1)
                        - self.ftsm_k2 * sig_pow(e[i], self.ftsm_a2)
                }
                _ => sig_pow(
                    (s[i] - e[i] - self.sigma1 * sig_pow(e[i], self.phi)) / self.sigma2,
                    self.p / self.l,
                ),
            };
            out[i] = ed + r[i];
        }
        out
    }
}
