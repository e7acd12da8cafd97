//! The Model Exchange functions (FMI 3.0, section 3.2): Event Mode and
//! Continuous-Time Mode, the time, the continuous states and their derivatives, the
//! event indicators. On a Co-Simulation instance, or an FMU that does not declare
//! Model Exchange, every one of them is an error.

use super::driver::Driver3;
use super::{Group3, State3};
use crate::entropy::{step_size, wild_real};
use crate::report::{Expect, Status, Violation, COMPUTE, ERROR, OK};
use crate::session::Comp;
use crate::values::Out;
use crate::Entropy;
use fmi3_host::RawFunction as F;
use std::ptr::null_mut;

impl Driver3<'_, '_> {
    pub(super) fn call_model_exchange(
        &mut self,
        e: &mut impl Entropy,
        function: F,
    ) -> Result<(), Violation> {
        let comp = self.s.pick_comp(e);
        let group = match function {
            F::fmi3EnterEventMode => Group3::EnterEventMode,
            F::fmi3UpdateDiscreteStates | F::fmi3EnterContinuousTimeMode => Group3::EventModeOnly,
            F::fmi3CompletedIntegratorStep | F::fmi3SetContinuousStates => {
                Group3::ContinuousTimeModeOnly
            }
            F::fmi3SetTime => Group3::SetTime,
            F::fmi3GetNumberOfEventIndicators | F::fmi3GetNumberOfContinuousStates => {
                Group3::NumberOf
            }
            _ => Group3::GetContinuous,
        };
        // Every one of them, the numbers of states and event indicators included ("can
        // only be called in Model Exchange", FMI 3.0, 2.3.2), needs a Model Exchange
        // instance.
        let declared = self.t.model_exchange();
        let me = self.s.mirror(comp).is_some_and(|m| m.me);
        let refused = !declared || !me || self.refused(comp, group);
        let legal = self.s.legal;
        let states = self.t.continuous_states();
        // The array functions: the model's count mostly, a wrong one sometimes, null.
        let expected = if function == F::fmi3GetEventIndicators {
            0
        } else {
            states
        };
        let n = if legal || e.chance(80) {
            expected
        } else {
            e.pick(&[0, 1, expected + 1, usize::MAX])
        };
        let null_array = !legal && e.chance(8) || n == usize::MAX;
        let mut array = Out::new(if n == usize::MAX { 0 } else { n }, f64::NAN, null_array);
        let x: Vec<f64> = (0..n.min(64))
            .map(|_| {
                if legal || e.chance(70) {
                    e.uniform(-1.0, 1.0)
                } else {
                    wild_real(e)
                }
            })
            .collect();
        let time = self.s.mirror(comp).map_or(0.0, |m| m.time);
        let t = if legal || e.chance(60) {
            time + step_size(e, true)
        } else {
            wild_real(e)
        };
        let start = self.s.mirror(comp).map_or(0.0, |m| m.start_time);
        let hostile = self
            .s
            .mirror(comp)
            .is_some_and(|m| m.hostile || m.extreme());
        let null_flags = !legal && e.chance(6);
        let expect = match function {
            _ if refused => ERROR,
            F::fmi3SetTime => Expect::error_if(!t.is_finite() || t < start, OK),
            F::fmi3SetContinuousStates => Expect::error_if(
                null_array && n > 0 || n != states || x.iter().any(|v| !v.is_finite()),
                OK,
            ),
            F::fmi3GetContinuousStateDerivatives
                if !(null_array && n > 0) && n == states && hostile =>
            {
                Expect::OneOf(COMPUTE)
            }
            F::fmi3GetContinuousStateDerivatives
            | F::fmi3GetEventIndicators
            | F::fmi3GetContinuousStates
            | F::fmi3GetNominalsOfContinuousStates => {
                Expect::error_if(null_array && n > 0 || n != expected, OK)
            }
            F::fmi3UpdateDiscreteStates
            | F::fmi3CompletedIntegratorStep
            | F::fmi3GetNumberOfEventIndicators
            | F::fmi3GetNumberOfContinuousStates => Expect::error_if(null_flags, OK),
            _ => OK,
        };
        let (c, before) = self.s.start(
            comp,
            format!(
                "{}(n {n}, null {null_array}, t {t:e}, null flags {null_flags})",
                function.name()
            ),
        );
        let f = self.f();
        let mut flags = [true; 5];
        let mut next = f64::NAN;
        let mut count = usize::MAX;
        let flag = |flags: &mut [bool; 5], i: usize| {
            if null_flags {
                null_mut()
            } else {
                &mut flags[i] as *mut bool
            }
        };
        let count_ptr = if null_flags {
            null_mut()
        } else {
            &mut count as *mut usize
        };
        let next_ptr = if null_flags {
            null_mut()
        } else {
            &mut next as *mut f64
        };
        let xs = if null_array {
            std::ptr::null()
        } else {
            x.as_ptr()
        };
        let a = array.ptr();
        // SAFETY: n values at the arrays unless null (n = usize::MAX only with null),
        // the flags live locals or null: the FMU must refuse what it cannot use.
        let got = unsafe {
            match function {
                F::fmi3EnterEventMode => (f.fmi3EnterEventMode)(c),
                F::fmi3UpdateDiscreteStates => {
                    let fs = flags.as_mut_ptr();
                    let p = |i: usize| if null_flags { null_mut() } else { fs.add(i) };
                    (f.fmi3UpdateDiscreteStates)(c, p(0), p(1), p(2), p(3), p(4), next_ptr)
                }
                F::fmi3EnterContinuousTimeMode => (f.fmi3EnterContinuousTimeMode)(c),
                F::fmi3CompletedIntegratorStep => {
                    let (a0, a1) = (flag(&mut flags, 0), flag(&mut flags, 1));
                    (f.fmi3CompletedIntegratorStep)(c, e.chance(50), a0, a1)
                }
                F::fmi3SetTime => (f.fmi3SetTime)(c, t),
                F::fmi3SetContinuousStates => (f.fmi3SetContinuousStates)(c, xs, n),
                F::fmi3GetContinuousStateDerivatives => {
                    (f.fmi3GetContinuousStateDerivatives)(c, a, n)
                }
                F::fmi3GetEventIndicators => (f.fmi3GetEventIndicators)(c, a, n),
                F::fmi3GetContinuousStates => (f.fmi3GetContinuousStates)(c, a, n),
                F::fmi3GetNominalsOfContinuousStates => {
                    (f.fmi3GetNominalsOfContinuousStates)(c, a, n)
                }
                F::fmi3GetNumberOfEventIndicators => {
                    (f.fmi3GetNumberOfEventIndicators)(c, count_ptr)
                }
                _ => (f.fmi3GetNumberOfContinuousStates)(c, count_ptr),
            }
        };
        let got = self.checked(function, comp, got, expect, before)?;
        if got != Status::Ok || !matches!(comp, Comp::Live(_)) {
            return Ok(());
        }
        let m = self.s.mirror_mut(comp).expect("an instance");
        let mut wrong = None;
        match function {
            F::fmi3EnterEventMode => m.state = State3::EventMode,
            F::fmi3EnterContinuousTimeMode => m.state = State3::ContinuousTimeMode,
            F::fmi3SetTime => m.time = t,
            F::fmi3SetContinuousStates => m.hostile |= x.iter().any(|v| v.abs() > 100.0),
            // No discrete state changes, nothing asks for another update; the next
            // time event, if any, lies ahead.
            F::fmi3UpdateDiscreteStates
                if flags[..4].iter().any(|b| *b)
                    || flags[4]
                        && next.partial_cmp(&m.time) != Some(std::cmp::Ordering::Greater) =>
            {
                wrong = Some(format!(
                    "flags {flags:?}, nextEventTime {next:e} at {:e}",
                    m.time
                ));
            }
            F::fmi3CompletedIntegratorStep if flags[0] || flags[1] => {
                wrong = Some(format!(
                    "enterEventMode {}, terminateSimulation {}",
                    flags[0], flags[1]
                ));
            }
            F::fmi3GetNumberOfContinuousStates if count != states => {
                wrong = Some(format!("{count} states, the model has {states}"))
            }
            F::fmi3GetNumberOfEventIndicators if count != 0 => {
                wrong = Some(format!("{count} event indicators, the model declares none"))
            }
            F::fmi3GetContinuousStateDerivatives
            | F::fmi3GetContinuousStates
            | F::fmi3GetNominalsOfContinuousStates => {
                if let Some(v) = array.values.iter().find(|v| !v.is_finite()) {
                    wrong = Some(format!("the value {v}"));
                }
                if function == F::fmi3GetNominalsOfContinuousStates
                    && array.values.iter().any(|v| *v <= 0.0)
                {
                    wrong = Some(format!("nominals {:?}", array.values));
                }
            }
            _ => {}
        }
        match wrong {
            Some(what) => Err(self
                .s
                .violation(format!("{} returned fmi3OK with {what}", function.name()))),
            None => Ok(()),
        }
    }
}
