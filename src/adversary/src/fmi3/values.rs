//! fmi3Get/fmi3Set of the four families the models have (Float64 with the time,
//! Int32, Int64 for enumerations, Boolean) and of those they do not have: the
//! expectation from the variables' attributes, the array sizes (nValues counts all
//! elements) and the state, one call per family, and the check of what a get read.

use super::driver::Driver3;
use super::{computes, Group3, Mirror3, State3};
use crate::entropy::wild_real;
use crate::report::{Expect, Status, Violation, COMPUTE, ERROR, OK};
use crate::session::Comp;
use crate::values::{in_ptr, near_start, Family, Out, Request};
use crate::Entropy;
use fmi2_export::{Causality, Initial, Start, Variability};
use fmi3_export::description::TIME_VALUE_REFERENCE;
use fmi3_export::{Fmi3Description, Fmi3Type, Fmi3Variable};
use fmi3_host::RawFunction as F;
use std::ffi::c_void;

/// What a get wrote where the FMU must not have written.
const POISON_REAL: f64 = f64::from_bits(0x7ff4_dead_beef_0000);
const POISON_INT: i64 = i64::MIN + 5;
const POISON_BYTE: u8 = 0xa5;

/// The value references of each family with variables, by index
/// ([`family_of`]): Float64 (and the time), Int32, Int64, Boolean.
pub(super) struct Families(pub [Family; 4]);

/// The call of `$function` of the table `$f` with `$arguments` when it is one of
/// `$name`s (the functions whose arguments are alike), `$otherwise` when not.
macro_rules! with_values_and_count {
    ($function:expr, $f:expr, $arguments:tt, [$($name:ident),* $(,)?] else $otherwise:expr) => {
        match $function {
            $(F::$name => ($f.$name)$arguments,)*
            _ => $otherwise,
        }
    };
}

/// The family index of a get or set with variables.
fn family_of(function: F) -> usize {
    match function {
        F::fmi3GetFloat64 | F::fmi3SetFloat64 => 0,
        F::fmi3GetInt32 | F::fmi3SetInt32 => 1,
        F::fmi3GetInt64 | F::fmi3SetInt64 => 2,
        _ => 3,
    }
}

fn accepts(family: usize, ty: Fmi3Type) -> bool {
    matches!(
        (family, ty),
        (0, Fmi3Type::Float64)
            | (1, Fmi3Type::Int32)
            | (2, Fmi3Type::Enumeration(_))
            | (3, Fmi3Type::Boolean)
    )
}

impl Families {
    pub fn new(d: &Fmi3Description) -> Self {
        Families([0, 1, 2, 3].map(|k| {
            let mut vrs: Vec<u32> = d
                .variables
                .iter()
                .filter(|v| accepts(k, v.ty))
                .map(|v| v.value_reference)
                .collect();
            if k == 0 {
                vrs.push(TIME_VALUE_REFERENCE);
            }
            Family::new(vrs)
        }))
    }
}

/// What the standard says about setting a variable in state `s`, from the
/// attributes of its (FMI 2.0) elements.
fn settable(d: &Fmi3Description, v: &Fmi3Variable, s: State3) -> bool {
    let a = d.source(v);
    match s {
        State3::Instantiated | State3::InitializationMode => {
            a.variability != Variability::Constant
                && (a.causality == Causality::Input
                    || matches!(a.initial, Some(Initial::Exact | Initial::Approx)))
        }
        State3::StepMode | State3::EventMode => {
            a.causality == Causality::Input
                || a.causality == Causality::Parameter && a.variability == Variability::Tunable
        }
        // Between events only the continuous inputs change (FMI 3.0, 3.2.1).
        State3::ContinuousTimeMode => {
            a.causality == Causality::Input && a.variability == Variability::Continuous
        }
        _ => false,
    }
}

fn computed(d: &Fmi3Description, v: &Fmi3Variable) -> bool {
    matches!(
        d.source(v).causality,
        Causality::Output | Causality::Local | Causality::CalculatedParameter
    )
}

impl Driver3<'_, '_> {
    /// The variable of `vr` in family `k` (None: unknown, or another family's;
    /// the time is handled by the callers).
    fn variable(&self, k: usize, vr: u32) -> Option<&Fmi3Variable> {
        self.t.description.variable(vr).filter(|v| accepts(k, v.ty))
    }

    /// The number of values `vrs` hold (None: one is unknown in family `k`).
    fn values_of(&self, k: usize, vrs: &[u32]) -> Option<usize> {
        vrs.iter()
            .map(|&vr| match vr {
                TIME_VALUE_REFERENCE if k == 0 => Some(1),
                _ => self.variable(k, vr).map(|v| v.len()),
            })
            .sum()
    }

    /// nValues: the true number of values mostly, a wrong one in illegal calls.
    fn n_values(&self, e: &mut impl Entropy, r: &Request, total: Option<usize>) -> usize {
        if r.huge {
            return r.n;
        }
        let total = total.unwrap_or(r.vrs.len());
        if self.s.legal || !e.chance(15) {
            total
        } else {
            e.pick(&[
                total + 1,
                total.saturating_sub(1),
                r.vrs.len(),
                0,
                2 * total,
            ])
        }
    }

    pub(super) fn call_get(&mut self, e: &mut impl Entropy, function: F) -> Result<(), Violation> {
        let comp = self.s.pick_comp(e);
        let k = family_of(function);
        let r = Request::pick(e, self.s.legal, &self.families.0[k]);
        let total = self.values_of(k, &r.vrs);
        let n_values = self.n_values(e, &r, total);
        let null_pointer = r.n > 0 && r.null_vr || n_values > 0 && r.null_value;
        let expect = if self.refused(comp, Group3::Get) || null_pointer || total != Some(n_values) {
            ERROR
        } else {
            let m = self.s.mirror(comp).expect("an instance");
            self.get_expectation(m, k, &r.vrs)
        };
        let (c, before) = self.s.start(
            comp,
            format!("{}({}, nValues {n_values})", function.name(), r.describe()),
        );
        let f = self.f();
        // The buffers hold nValues values (never fewer, so that an FMU that wrote
        // past a wrong count would write into them, not past them).
        let len = if r.huge { 0 } else { n_values };
        let mut reals = Out::new(len, POISON_REAL, r.null_value);
        let mut ints = Out::new(len, POISON_INT as i32, r.null_value);
        let mut longs = Out::new(len, POISON_INT, r.null_value);
        let mut bytes = Out::new(len, POISON_BYTE, r.null_value);
        let (vr, n) = (r.vr_ptr(), r.n);
        // SAFETY: n references and n_values values at the pointers unless null (both
        // null with huge counts): the FMU must refuse those before reading or writing.
        let got = unsafe {
            match function {
                F::fmi3GetFloat64 => (f.fmi3GetFloat64)(c, vr, n, reals.ptr(), n_values),
                F::fmi3GetInt32 => (f.fmi3GetInt32)(c, vr, n, ints.ptr(), n_values),
                F::fmi3GetInt64 => (f.fmi3GetInt64)(c, vr, n, longs.ptr(), n_values),
                _ => (f.fmi3GetBoolean)(c, vr, n, bytes.ptr(), n_values),
            }
        };
        let got = self.checked(function, comp, got, expect, before)?;
        if got == Status::Ok && matches!(comp, Comp::Live(_)) && !r.null_value {
            let m = self.s.mirror(comp).expect("an instance").clone();
            self.check_read(
                function,
                &m,
                &r.vrs,
                (&reals.values, &longs.values, &bytes.values),
            )?;
        }
        Ok(())
    }

    /// A get of known references with the right count: OK, or any outcome of a
    /// computation when it computes with hostile numbers; a computed value in
    /// Instantiated is an error.
    fn get_expectation(&self, m: &Mirror3, k: usize, vrs: &[u32]) -> Expect {
        let d = &self.t.description;
        let any_computed = vrs
            .iter()
            .filter_map(|&vr| self.variable(k, vr))
            .any(|v| computed(d, v));
        if any_computed && m.state == State3::Instantiated {
            ERROR
        } else if any_computed && computes(m) && (m.hostile || m.extreme()) {
            Expect::OneOf(COMPUTE)
        } else {
            OK
        }
    }

    /// What fmi3OK promises of the values read: every value written, finite
    /// Float64s, the time the model's, enumeration values that are items, Booleans
    /// 0 or 1.
    fn check_read(
        &self,
        function: F,
        m: &Mirror3,
        vrs: &[u32],
        (reals, longs, bytes): (&[f64], &[i64], &[u8]),
    ) -> Result<(), Violation> {
        let d = &self.t.description;
        let mut at = 0;
        for &vr in vrs {
            let len = if vr == TIME_VALUE_REFERENCE && function == F::fmi3GetFloat64 {
                if reals[at].to_bits() != m.time.to_bits() {
                    return Err(self.s.violation(format!(
                        "fmi3GetFloat64 read the time {:e}, the model's is {:e}",
                        reals[at], m.time
                    )));
                }
                1
            } else {
                let v = self.variable(family_of(function), vr).expect("known");
                let range = at..at + v.len();
                let bad = match function {
                    F::fmi3GetFloat64 => reals[range]
                        .iter()
                        .find(|x| !x.is_finite())
                        .map(|x| x.to_string()),
                    F::fmi3GetInt64 => {
                        let Fmi3Type::Enumeration(t) = v.ty else {
                            unreachable!("Int64 variables are enumerations")
                        };
                        let en = d.base.enumeration(t).expect("declared");
                        longs[range]
                            .iter()
                            .find(|x| !i32::try_from(**x).is_ok_and(|x| en.contains(x)))
                            .map(|x| x.to_string())
                    }
                    F::fmi3GetBoolean => {
                        bytes[range].iter().find(|x| **x > 1).map(|x| x.to_string())
                    }
                    _ => None,
                };
                if let Some(x) = bad {
                    return Err(self.s.violation(format!(
                        "{} returned fmi3OK with the value {x} for {}",
                        function.name(),
                        v.name
                    )));
                }
                v.len()
            };
            at += len;
        }
        Ok(())
    }

    pub(super) fn call_set(&mut self, e: &mut impl Entropy, function: F) -> Result<(), Violation> {
        let comp = self.s.pick_comp(e);
        let k = family_of(function);
        let legal = self.s.legal;
        let mut r = Request::pick(e, legal, &self.families.0[k]);
        // Inputs more often than anything else: the sets that follow the sequence.
        if k == 0 && !r.huge && (legal || e.chance(50)) {
            let d = &self.t.description;
            let inputs: Vec<u32> = d
                .variables
                .iter()
                .filter(|v| v.ty == Fmi3Type::Float64 && d.source(v).causality == Causality::Input)
                .map(|v| v.value_reference)
                .collect();
            for vr in r.vrs.iter_mut() {
                *vr = inputs[e.below(inputs.len())];
            }
        }
        let total = self.values_of(k, &r.vrs);
        let n_values = self.n_values(e, &r, total);
        let (mut reals, mut longs) = self.set_values(e, k, &r.vrs);
        // At least nValues values (padded), so that the FMU reads nothing past them.
        reals.resize(reals.len().max(n_values).min(1 << 16), 0.0);
        longs.resize(longs.len().max(n_values).min(1 << 16), 0);
        let ints: Vec<i32> = longs.iter().map(|x| *x as i32).collect();
        let bytes: Vec<u8> = longs.iter().map(|x| *x as u8).collect();
        let state = self.s.mirror(comp).map(|m| m.state);
        let null_pointer = r.n > 0 && r.null_vr || n_values > 0 && r.null_value;
        let (mut hostile, mut tunes) = (false, false);
        let expect = if self.refused(comp, Group3::Set) || null_pointer || total != Some(n_values) {
            Status::Error
        } else {
            let state = state.expect("an instance");
            self.set_expectation(
                k,
                state,
                &r.vrs,
                (&reals, &longs),
                (&mut hostile, &mut tunes),
            )
        };
        let shown = if k == 0 {
            format!("{:?}", &reals[..reals.len().min(12)])
        } else {
            format!("{:?}", &longs[..longs.len().min(12)])
        };
        let (c, before) = self.s.start(
            comp,
            format!(
                "{}({}, nValues {n_values}, values {shown})",
                function.name(),
                r.describe()
            ),
        );
        let f = self.f();
        let (vr, n, null) = (r.vr_ptr(), r.n, r.null_value);
        // SAFETY: n references and at least n_values values at the pointers unless
        // null (both null with huge counts): the FMU must refuse those before reading.
        let got = unsafe {
            match function {
                F::fmi3SetFloat64 => (f.fmi3SetFloat64)(c, vr, n, in_ptr(&reals, null), n_values),
                F::fmi3SetInt32 => (f.fmi3SetInt32)(c, vr, n, in_ptr(&ints, null), n_values),
                F::fmi3SetInt64 => (f.fmi3SetInt64)(c, vr, n, in_ptr(&longs, null), n_values),
                _ => (f.fmi3SetBoolean)(c, vr, n, in_ptr(&bytes, null), n_values),
            }
        };
        let (got, expect) = (Status::from_fmi3(got), (expect, tunes, hostile));
        (self.s).check_set(function as usize, comp, got, expect, before)
    }

    /// The values of a set, element by element: start values and plausible ones in
    /// legal calls, wild ones otherwise (Float64s in the first vector, the integer
    /// families and Booleans in the second).
    fn set_values(&self, e: &mut impl Entropy, k: usize, vrs: &[u32]) -> (Vec<f64>, Vec<i64>) {
        let d = &self.t.description;
        let legal = self.s.legal;
        let (mut reals, mut longs) = (Vec::new(), Vec::new());
        for &vr in vrs {
            let v = self.variable(k, vr);
            let len = v.map_or(1, |v| v.len());
            let starts = v.map(|v| d.starts(v)).unwrap_or_default();
            for i in 0..len {
                let start = starts.get(i).copied();
                let input = v.is_some_and(|v| d.source(v).causality == Causality::Input);
                match k {
                    0 => reals.push(match (v, start) {
                        (Some(_), Some(Start::Real(s))) if !input && (legal || e.chance(60)) => {
                            near_start(e, legal, s)
                        }
                        // A valid but huge input now and then: the plant diverges
                        // (Discard), as a master's runaway controller would make it.
                        (Some(_), _) if input && e.chance(4) => {
                            e.pick(&[1e300, -1e300, f64::MAX, 1e6])
                        }
                        (Some(_), _) if legal || e.chance(60) => e.uniform(-20.0, 20.0),
                        _ => wild_real(e),
                    }),
                    2 => longs.push(match v.map(|v| v.ty) {
                        Some(Fmi3Type::Enumeration(t)) if legal || e.chance(70) => {
                            let items = d.base.enumeration(t).map_or(1, |en| en.items.len());
                            1 + e.below(items) as i64
                        }
                        _ => e.pick(&[0, -1, 7, i32::MAX as i64 + 1, i64::MIN, 2]),
                    }),
                    1 => longs.push(e.pick(&[0, -1, 7, i32::MAX as i64, i32::MIN as i64, 2])),
                    _ => longs.push(match start {
                        Some(Start::Boolean(b)) if legal => b as i64,
                        _ => e.pick(&[0, 1, 1, 0, 2, 255]),
                    }),
                }
            }
        }
        (reals, longs)
    }

    /// A set of known references with the right count in a state that allows sets:
    /// OK unless a variable may not be set now or a value is out of its range or
    /// enumeration. Sets `hostile` and `tunes` as the FMI 2.0 driver does.
    fn set_expectation(
        &self,
        k: usize,
        state: State3,
        vrs: &[u32],
        (reals, longs): (&[f64], &[i64]),
        (hostile, tunes): (&mut bool, &mut bool),
    ) -> Status {
        let d = &self.t.description;
        let mut at = 0;
        for &vr in vrs {
            // The time is get only.
            let Some(v) = self.variable(k, vr) else {
                return Status::Error;
            };
            if !settable(d, v, state) {
                return Status::Error;
            }
            let a = d.source(v);
            *tunes |= matches!(state, State3::StepMode | State3::EventMode)
                && a.causality == Causality::Parameter
                && a.variability == Variability::Tunable;
            let starts = d.starts(v);
            for i in 0..v.len() {
                let start = starts.get(i).copied();
                let changes = |x: Start| a.causality != Causality::Input && start != Some(x);
                match v.ty {
                    Fmi3Type::Float64 => {
                        let x = reals[at + i];
                        if !(x.is_finite() && x >= v.min && x <= v.max) {
                            return Status::Error;
                        }
                        *hostile |= x.abs() > 100.0 || changes(Start::Real(x));
                    }
                    Fmi3Type::Enumeration(t) => {
                        let x = longs[at + i];
                        let en = d.base.enumeration(t).expect("declared");
                        if !i32::try_from(x).is_ok_and(|x| en.contains(x)) {
                            return Status::Error;
                        }
                        *hostile |= changes(Start::Integer(x as i32));
                    }
                    Fmi3Type::Int32 => {
                        let x = longs[at + i] as i32;
                        *hostile |= changes(Start::Integer(x));
                    }
                    Fmi3Type::Boolean => {
                        *hostile |= changes(Start::Boolean(longs[at + i] as u8 != 0))
                    }
                }
            }
            at += v.len();
        }
        Status::Ok
    }

    /// The families without variables: only the empty call succeeds (where the state
    /// allows the get or set), any value reference is refused.
    pub(super) fn call_no_variables(
        &mut self,
        e: &mut impl Entropy,
        function: F,
    ) -> Result<(), Violation> {
        let comp = self.s.pick_comp(e);
        let get = function.name().starts_with("fmi3Get");
        // The references of the families with variables, and unknown ones.
        let k = e.below(4);
        let r = Request::pick(e, self.s.legal, &self.families.0[k]);
        let group = if get { Group3::Get } else { Group3::Set };
        let expect = Expect::error_if(self.refused(comp, group) || r.n > 0, OK);
        let (c, before) = self
            .s
            .start(comp, format!("{}({})", function.name(), r.describe()));
        let f = self.f();
        // Room for n values of any type (8 bytes each, sizes included), or null.
        let len = if r.huge { 0 } else { r.n };
        let mut buffer = Out::new(len, 0u64, r.null_value);
        let mut sizes = Out::new(len, 0usize, r.null_value);
        let (vr, n, p) = (r.vr_ptr(), r.n, buffer.ptr() as *mut c_void);
        let s = sizes.ptr();
        // SAFETY: n references and room for n values unless null: the FMU must refuse
        // any reference before it reads or writes a value.
        let got = unsafe {
            with_values_and_count!(function, f, (c, vr, n, p.cast(), n), [
                fmi3GetFloat32, fmi3GetInt8, fmi3GetUInt8, fmi3GetInt16, fmi3GetUInt16,
                fmi3GetUInt32, fmi3GetUInt64, fmi3GetString, fmi3SetFloat32, fmi3SetInt8,
                fmi3SetUInt8, fmi3SetInt16, fmi3SetUInt16, fmi3SetUInt32, fmi3SetUInt64,
                fmi3SetString,
            ] else match function {
                F::fmi3GetBinary => (f.fmi3GetBinary)(c, vr, n, s, p.cast(), n),
                F::fmi3SetBinary => (f.fmi3SetBinary)(c, vr, n, s, p.cast(), n),
                F::fmi3GetClock => (f.fmi3GetClock)(c, vr, n, p.cast()),
                _ => (f.fmi3SetClock)(c, vr, n, p.cast()),
            })
        };
        self.checked(function, comp, got, expect, before)?;
        Ok(())
    }
}
