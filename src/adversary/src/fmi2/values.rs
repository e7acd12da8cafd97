//! fmi2Get{Real,Integer,Boolean,String} and fmi2Set{...}: the expectation from the
//! variables' attributes and the model's state, one call per store, and the check
//! of what a get returned.

use super::driver::{store_index, Driver};
use super::{settable, Group, State};
use crate::entropy::wild_real;
use crate::report::{Expect, Status, Violation, COMPUTE, ERROR, OK};
use crate::session::Comp;
use crate::values::{in_ptr, near_start, Out, Request};
use crate::Entropy;
use fmi2_export::{Causality, Start, Store, VarType, Variability};
use std::ffi::{c_char, c_int};
use std::ptr::null;

/// What a get wrote where the FMU must not have written: a NaN with a payload.
const POISON_REAL: f64 = f64::from_bits(0x7ff4_dead_beef_0000);
const POISON_INT: c_int = i32::MIN + 5;

/// The store of fmi2Get*/fmi2Set* number `function` (String: None).
fn store_of(function: usize) -> Option<Store> {
    match function {
        10 | 14 => Some(Store::Real),
        11 | 15 => Some(Store::Integer),
        12 | 16 => Some(Store::Boolean),
        _ => None,
    }
}

impl Driver<'_, '_> {
    /// The instance, the store and the arguments of get or set number `function`
    /// (fmi2GetString, fmi2SetString: the layer has no String variables; the
    /// Boolean store's references, which are unknown as Strings).
    fn pick_request(&mut self, e: &mut impl Entropy, function: usize) -> (Comp, Store, Request) {
        let comp = self.s.pick_comp(e);
        let store = store_of(function).unwrap_or(Store::Boolean);
        let family = &self.vars.families[store_index(store)];
        (comp, store, Request::pick(e, self.s.legal, family))
    }

    pub(super) fn call_get(
        &mut self,
        e: &mut impl Entropy,
        function: usize,
    ) -> Result<(), Violation> {
        let (comp, store, r) = self.pick_request(e, function);
        let expect = if self.refused(comp, Group::Get) || r.null_vr && r.n > 0 {
            ERROR
        } else if store_of(function).is_none() {
            Expect::error_if(r.n > 0, OK)
        } else if r.null_value && r.n > 0 {
            ERROR
        } else {
            self.get_expectation(comp, store, &r.vrs)
        };
        let name = fmi2_host::FUNCTION_NAMES[function];
        let (c, before) = self.s.start(comp, format!("{name}({})", r.describe()));
        let f = self.f();
        let len = if r.huge { 0 } else { r.n };
        let mut reals = Out::new(len, POISON_REAL, r.null_value);
        let mut ints = Out::new(len, POISON_INT, r.null_value);
        let mut strings = Out::new(len, null::<c_char>(), r.null_value);
        let (vr, n) = (r.vr_ptr(), r.n);
        // SAFETY: n values at each pointer unless it is null (or n is huge, when both
        // are null): the FMU must refuse those before reading or writing.
        let got = unsafe {
            match function {
                10 => (f.fmi2GetReal)(c, vr, n, reals.ptr()),
                11 => (f.fmi2GetInteger)(c, vr, n, ints.ptr()),
                12 => (f.fmi2GetBoolean)(c, vr, n, ints.ptr()),
                _ => (f.fmi2GetString)(c, vr, n, strings.ptr()),
            }
        };
        let got = Status::from(got);
        self.s.check(function, comp, got, expect, before)?;
        // A read that cannot be computed (fmi2Discard) changes nothing: the instance
        // stays in its state, other inputs may be set.
        if matches!(comp, Comp::Live(_)) && got == Status::Ok && !r.null_value && n > 0 {
            self.check_read(function, &r.vrs, &reals.values, &ints.values)?;
        }
        Ok(())
    }

    /// A get of known references: OK, or any outcome of a computation when it
    /// computes with hostile numbers; an unknown reference is an error.
    fn get_expectation(&self, comp: Comp, store: Store, vrs: &[u32]) -> Expect {
        let mut any_computed = false;
        for vr in vrs {
            match self.vars.find(store, *vr) {
                None => return ERROR,
                Some(v) => any_computed |= v.is_computed(),
            }
        }
        let m = self.s.mirror(comp).expect("an instance");
        // Terminated after a good step: a read computes the final values.
        let computes = any_computed
            && (matches!(m.state, State::InitializationMode | State::StepComplete)
                || m.state == State::Terminated && !m.halted);
        if computes && (m.hostile || m.extreme()) {
            Expect::OneOf(COMPUTE)
        } else {
            OK
        }
    }

    /// What fmi2OK promises of the values read: finite Reals, enumeration values
    /// that are items, Booleans 0 or 1.
    fn check_read(
        &self,
        function: usize,
        vrs: &[u32],
        reals: &[f64],
        ints: &[c_int],
    ) -> Result<(), Violation> {
        match function {
            10 => {
                if let Some(x) = reals.iter().find(|x| !x.is_finite()) {
                    return Err(self
                        .s
                        .violation(format!("fmi2GetReal returned fmi2OK with the value {x}")));
                }
            }
            11 => {
                for (vr, x) in vrs.iter().zip(ints) {
                    let v = self.vars.find(Store::Integer, *vr).expect("known");
                    if let VarType::Enumeration(t) = v.ty {
                        let ok = self
                            .t
                            .description
                            .enumeration(t)
                            .is_some_and(|en| en.contains(*x));
                        if !ok {
                            return Err(self
                                .s
                                .violation(format!("fmi2GetInteger returned {x} for {}", v.name)));
                        }
                    }
                }
            }
            12 => {
                if let Some(x) = ints.iter().find(|x| **x != 0 && **x != 1) {
                    return Err(self.s.violation(format!("fmi2GetBoolean returned {x}")));
                }
            }
            _ => {}
        }
        Ok(())
    }

    pub(super) fn call_set(
        &mut self,
        e: &mut impl Entropy,
        function: usize,
    ) -> Result<(), Violation> {
        let (comp, store, mut r) = self.pick_request(e, function);
        let legal = self.s.legal;
        // Inputs more often than anything else: the sets that follow the sequence.
        if function == 14 && !r.huge && (legal || e.chance(50)) {
            let inputs: Vec<u32> = self.vars.by_store[0]
                .iter()
                .filter(|v| v.causality == Causality::Input)
                .map(|v| v.value_reference)
                .collect();
            for vr in r.vrs.iter_mut() {
                *vr = inputs[e.below(inputs.len())];
            }
        }
        let (reals, ints) = self.set_values(e, store, &r.vrs);
        let strings: Vec<*const c_char> = vec![c"text".as_ptr(); r.vrs.len()];
        let state = self.s.mirror(comp).map(|m| m.state);
        let mut hostile = false;
        let mut tunes = false;
        let expect = if self.refused(comp, Group::Set) || r.null_vr && r.n > 0 {
            Status::Error
        } else if store_of(function).is_none() {
            if r.n == 0 {
                Status::Ok
            } else {
                Status::Error
            }
        } else if r.null_value && r.n > 0 {
            Status::Error
        } else {
            let state = state.expect("an instance");
            self.set_expectation(
                store,
                state,
                &r.vrs,
                (&reals, &ints),
                (&mut hostile, &mut tunes),
            )
        };
        let name = fmi2_host::FUNCTION_NAMES[function];
        let (c, before) = self.s.start(
            comp,
            format!("{name}({}, values {reals:?}{ints:?})", r.describe()),
        );
        let f = self.f();
        let (vr, n, null_value) = (r.vr_ptr(), r.n, r.null_value);
        // SAFETY: n values at each pointer unless it is null (or n is huge, when both
        // are null): the FMU must refuse those before reading.
        let got = unsafe {
            match function {
                14 => (f.fmi2SetReal)(c, vr, n, in_ptr(&reals, null_value)),
                15 => (f.fmi2SetInteger)(c, vr, n, in_ptr(&ints, null_value)),
                16 => (f.fmi2SetBoolean)(c, vr, n, in_ptr(&ints, null_value)),
                _ => (f.fmi2SetString)(c, vr, n, in_ptr(&strings, null_value)),
            }
        };
        let expect = (expect, tunes, hostile);
        (self.s).check_set(function, comp, got.into(), expect, before)
    }

    /// The values of a set: start values and plausible ones in legal calls, wild
    /// ones otherwise.
    fn set_values(
        &self,
        e: &mut impl Entropy,
        store: Store,
        vrs: &[u32],
    ) -> (Vec<f64>, Vec<c_int>) {
        let legal = self.s.legal;
        let mut reals = Vec::with_capacity(vrs.len());
        let mut ints = Vec::with_capacity(vrs.len());
        for vr in vrs {
            let v = self.vars.find(store, *vr);
            match store {
                Store::Real => reals.push(match v {
                    Some(v) if legal || e.chance(60) => match v.start {
                        Some(Start::Real(s)) if v.causality != Causality::Input => {
                            near_start(e, legal, s)
                        }
                        _ => e.uniform(-20.0, 20.0),
                    },
                    _ => wild_real(e),
                }),
                Store::Integer => ints.push(match v.map(|v| &v.ty) {
                    Some(VarType::Enumeration(t)) if legal || e.chance(70) => {
                        let items = self
                            .t
                            .description
                            .enumeration(t)
                            .map_or(1, |en| en.items.len());
                        1 + e.below(items) as i32
                    }
                    _ => e.pick(&[0, -1, 7, i32::MAX, i32::MIN, 2]),
                }),
                Store::Boolean => ints.push(match v.and_then(|v| v.start) {
                    Some(Start::Boolean(b)) if legal => b as c_int,
                    _ => e.pick(&[0, 1, 1, 0, 2, -1]),
                }),
            }
        }
        (reals, ints)
    }

    /// A set of known, valid arguments in a state that allows sets: OK unless a
    /// variable may not be set now or a value is out of its range or enumeration.
    /// Sets `hostile` (the value changes a parameter or is large) and `tunes` (a
    /// tunable parameter in step complete).
    fn set_expectation(
        &self,
        store: Store,
        state: State,
        vrs: &[u32],
        (reals, ints): (&[f64], &[c_int]),
        (hostile, tunes): (&mut bool, &mut bool),
    ) -> Status {
        for (k, vr) in vrs.iter().enumerate() {
            let Some(v) = self.vars.find(store, *vr) else {
                return Status::Error;
            };
            if !settable(v, state) {
                return Status::Error;
            }
            *tunes |= state == State::StepComplete
                && v.causality == Causality::Parameter
                && v.variability == Variability::Tunable;
            let changes = |start: Start| v.causality != Causality::Input && v.start != Some(start);
            match &v.ty {
                VarType::Real { min, max, .. } => {
                    let x = reals[k];
                    if !x.is_finite() || min.is_some_and(|m| x < m) || max.is_some_and(|m| x > m) {
                        return Status::Error;
                    }
                    *hostile |= x.abs() > 100.0 || changes(Start::Real(x));
                }
                VarType::Enumeration(t) => {
                    let x = ints[k];
                    if !self
                        .t
                        .description
                        .enumeration(t)
                        .is_some_and(|en| en.contains(x))
                    {
                        return Status::Error;
                    }
                    *hostile |= changes(Start::Integer(x));
                }
                VarType::Integer => *hostile |= changes(Start::Integer(ints[k])),
                VarType::Boolean => *hostile |= changes(Start::Boolean(ints[k] != 0)),
            }
        }
        Status::Ok
    }
}
