//! What the hot get and set calls check of each FMI 3.0 value reference, folded into
//! one small entry ([`Slot`]) built once per instance from the description, so that a
//! call checks a reference with one table load and one bit test:
//!
//! - `readable`: one bit per get/set family the variable belongs to (none for an
//!   unused value reference), so "known and of this family" is one test;
//! - `settable`: per family, the states in which a set may change it (the rules of
//!   [`crate::values`]: parameters and inputs before initialization, tunable ones and
//!   inputs in Step and Event Mode, continuous inputs only in Continuous-Time Mode),
//!   so "known, of this family and settable now" is one test against the call's
//!   family-shifted state bit;
//! - the range as two finite bounds (`lo`, `hi`): `lo <= x && x <= hi` refuses exactly
//!   what "finite and within [min, max]" refuses (an undeclared bound is the largest
//!   finite double, which rejects the infinities; NaN fails every comparison);
//! - where the values are: the elements of a variable are, for every model of the
//!   project, consecutive FMI 2.0 value references, so a get or set moves them as one
//!   run of the store (`first`, `len`) instead of one index per element.
//!
//! A refused reference goes to the cold paths of [`crate::values`], which find out
//! which rule it broke and log the same message as before.

use crate::description::{Fmi3Description, Fmi3Type, TIME_VALUE_REFERENCE};
use fmi_export::session::StateMachine;

/// `flags`: a variable the model computes (a read may need the outputs refreshed, and
/// none exists before Initialization Mode).
pub(crate) const COMPUTED: u8 = 1;
/// `flags`: a tunable parameter (a set in Step or Event Mode goes through `Model::tune`).
pub(crate) const TUNABLE: u8 = 2;
/// `flags`: the elements are one run of the store, starting at `first`.
pub(crate) const CONTIGUOUS: u8 = 4;

/// The index in [`Slot::readable`] and [`Slot::settable`] of the family of the
/// Float64 calls, the Int32 ones, the Int64 ones (enumerations) and the Boolean ones
/// (the families the models' variables have).
pub(crate) const FLOAT64: u32 = 0;
pub(crate) const INT32: u32 = 1;
pub(crate) const INT64: u32 = 2;
pub(crate) const BOOLEAN: u32 = 3;

/// The checks and the place of one value reference (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Slot {
    /// The output groups a read needs current.
    pub needs: u64,
    /// The output groups a set makes stale.
    pub invalidates: u64,
    /// The range of a Float64 as finite bounds.
    pub lo: f64,
    pub hi: f64,
    /// The index into the store of the first element, when [`CONTIGUOUS`].
    pub first: u32,
    /// The number of values.
    pub len: u32,
    /// Bit `8 f + s`: settable by the set of family `f` in the state of bit `s`.
    pub settable: u32,
    /// Bit `f`: read by the get of family `f`.
    pub readable: u8,
    pub flags: u8,
}

impl Slot {
    const UNUSED: Slot = Slot {
        needs: 0,
        invalidates: 0,
        lo: -f64::MAX,
        hi: f64::MAX,
        first: 0,
        len: 0,
        settable: 0,
        readable: 0,
        flags: 0,
    };
}

/// The table of an instance: one slot per FMI 3.0 value reference of its description.
pub(crate) struct ValueTable {
    slots: Vec<Slot>,
}

impl ValueTable {
    /// The slots of the variables of `d` under the state machine `S` (its states are
    /// bits of a byte, so that the four families' masks fit a u32).
    pub(crate) fn new<S: StateMachine>(d: &Fmi3Description) -> Self {
        let state = |s: S| {
            assert!(
                s.bits() < 256,
                "a state of the FMI 3.0 machine is a bit of a byte"
            );
            s.bits()
        };
        let mut slots = vec![Slot::UNUSED; d.variables.len() + 1];
        slots[TIME_VALUE_REFERENCE as usize] = Slot {
            len: 1,
            readable: 1 << FLOAT64,
            ..Slot::UNUSED
        };
        for v in &d.variables {
            let a = d.access(v.value_reference);
            let family = match v.ty {
                Fmi3Type::Float64 => FLOAT64,
                Fmi3Type::Int32 => INT32,
                Fmi3Type::Enumeration(_) => INT64,
                Fmi3Type::Boolean => BOOLEAN,
            };
            let mut states = 0u32;
            if a.settable_before_init {
                states |= state(S::INSTANTIATED) | state(S::INITIALIZATION_MODE);
            }
            if a.settable_after_init {
                states |= state(S::STEPPING) | state(S::EVENT_MODE);
                if a.input {
                    // Between events only continuous inputs change (FMI 3.0, 3.2.1).
                    states |= state(S::CONTINUOUS_TIME_MODE);
                }
            }
            let elements = d.elements_of(a);
            let contiguous = !elements.is_empty()
                && (elements.iter().enumerate())
                    .all(|(i, &e)| Some(e) == elements[0].checked_add(i as u32));
            let mut flags = 0;
            if a.computed {
                flags |= COMPUTED;
            }
            if a.tunable {
                flags |= TUNABLE;
            }
            if contiguous {
                flags |= CONTIGUOUS;
            }
            slots[v.value_reference as usize] = Slot {
                needs: a.needs,
                invalidates: a.invalidates,
                lo: a.min.max(-f64::MAX),
                hi: a.max.min(f64::MAX),
                first: elements.first().copied().unwrap_or(0),
                len: a.len,
                settable: states << (8 * family),
                readable: 1 << family,
                flags,
            };
        }
        ValueTable { slots }
    }

    /// The slot of `vr` (an unused one, which every check refuses, for an unknown one).
    #[inline(always)]
    pub(crate) fn slot(&self, vr: u32) -> &Slot {
        self.slots.get(vr as usize).unwrap_or(&Slot::UNUSED)
    }
}

/// The most value references, and runs of the store, a [`Checked`] call holds.
pub(crate) const REMEMBERED: usize = 16;

/// A run of the store a checked call moves: `len` values from index `first`, each
/// set value within [`lo`, `hi`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Run {
    pub first: u32,
    pub len: u32,
    pub lo: f64,
    pub hi: f64,
}

/// What the full check of one call's value references found, kept for the next call
/// with the same references (a master passes the same arrays every step): the
/// number of values, the output groups to refresh or make stale, the union of the
/// flags, the states in which every reference is settable, and the runs of the store
/// the values go to or come from, adjacent runs with the same bounds merged. A call
/// whose references equal these, one by one, needs no table lookup per reference;
/// what depends on the call itself (its count, the state, each value) is checked
/// every time, and anything refused is checked again in full, so the refusal is the
/// one the full check makes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Checked {
    /// The number of references held (0: none, nothing is remembered).
    count: usize,
    vrs: [u32; REMEMBERED],
    pub total: usize,
    pub needs: u64,
    pub invalidates: u64,
    pub flags: u8,
    /// The intersection of the slots' [`Slot::settable`].
    pub settable: u32,
    runs: usize,
    run: [Run; REMEMBERED],
}

impl Default for Checked {
    fn default() -> Self {
        Checked {
            count: 0,
            vrs: [0; REMEMBERED],
            total: 0,
            needs: 0,
            invalidates: 0,
            flags: 0,
            settable: 0,
            runs: 0,
            run: [Run::default(); REMEMBERED],
        }
    }
}

impl Checked {
    /// Whether `vrs` are the references held, one by one.
    #[inline(always)]
    pub(crate) fn holds(&self, vrs: &[u32]) -> bool {
        if vrs.len() != self.count {
            return false;
        }
        let mut same = true;
        for (a, b) in vrs.iter().zip(&self.vrs) {
            same &= a == b;
        }
        same
    }

    /// The runs of the store, in the order of the references.
    #[inline(always)]
    pub(crate) fn runs(&self) -> &[Run] {
        &self.run[..self.runs]
    }

    /// Remembers `vrs`, which passed the full check, with what their slots say;
    /// forgets instead when they do not fit (too many, not runs of the store: the
    /// independent variable, elements scattered in the store).
    pub(crate) fn remember(&mut self, table: &ValueTable, vrs: &[u32]) {
        self.count = 0;
        if vrs.len() > REMEMBERED {
            return;
        }
        let mut c = Checked {
            settable: u32::MAX,
            ..Checked::default()
        };
        for (i, &vr) in vrs.iter().enumerate() {
            let s = table.slot(vr);
            if s.flags & CONTIGUOUS == 0 {
                return;
            }
            c.vrs[i] = vr;
            c.total += s.len as usize;
            c.needs |= s.needs;
            c.invalidates |= s.invalidates;
            c.flags |= s.flags;
            c.settable &= s.settable;
            let run = Run {
                first: s.first,
                len: s.len,
                lo: s.lo,
                hi: s.hi,
            };
            match c.runs.checked_sub(1).map(|last| &mut c.run[last]) {
                Some(last)
                    if last.first + last.len == run.first
                        && (last.lo, last.hi) == (run.lo, run.hi) =>
                {
                    last.len += run.len
                }
                _ => {
                    c.run[c.runs] = run;
                    c.runs += 1;
                }
            }
        }
        c.count = vrs.len();
        *self = c;
    }
}

/// What a set of `family` in the state of bit `state` tests [`Slot::settable`] against.
#[inline(always)]
pub(crate) fn settable_now(state: u32, family: u32) -> u32 {
    state << (8 * family)
}

/// The calls of an instance that remember their last checked references: the hot
/// gets and sets of a co-simulation step.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Calls {
    pub get_float64: Checked,
    pub set_float64: Checked,
    pub get_boolean: Checked,
    pub set_boolean: Checked,
}

/// Copies `src` into `dst` (of the same length) as `f` converts each value. The runs
/// are short (one element per joint, or two such arrays): lengths up to 8 are copied
/// inline rather than by a call of `memcpy`, which costs more than such a copy.
#[inline(always)]
pub(crate) fn copy_run<T: Copy, U: Copy>(dst: &mut [T], src: &[U], f: impl Fn(U) -> T) {
    #[inline(always)]
    fn fixed<T: Copy, U: Copy, const N: usize>(dst: &mut [T], src: &[U], f: impl Fn(U) -> T) {
        let (dst, src): (&mut [T; N], &[U; N]) = match (dst.try_into(), src.try_into()) {
            (Ok(d), Ok(s)) => (d, s),
            _ => unreachable!("copy_run: the lengths are equal"),
        };
        for i in 0..N {
            dst[i] = f(src[i]);
        }
    }
    match src.len() {
        0 => {}
        1 => fixed::<T, U, 1>(dst, src, f),
        2 => fixed::<T, U, 2>(dst, src, f),
        3 => fixed::<T, U, 3>(dst, src, f),
        4 => fixed::<T, U, 4>(dst, src, f),
        5 => fixed::<T, U, 5>(dst, src, f),
        6 => fixed::<T, U, 6>(dst, src, f),
        7 => fixed::<T, U, 7>(dst, src, f),
        8 => fixed::<T, U, 8>(dst, src, f),
        _ => {
            for (d, &s) in dst.iter_mut().zip(src) {
                *d = f(s);
            }
        }
    }
}

/// The values of `runs` of `store` into `out` (their total length), in order.
#[inline(always)]
pub(crate) fn read_runs<T: Copy, S: Copy>(
    runs: &[Run],
    out: &mut [T],
    store: &[S],
    f: impl Fn(S) -> T + Copy,
) {
    let mut rest = out;
    for r in runs {
        let (first, n) = (r.first as usize, r.len as usize);
        let (here, after) = std::mem::take(&mut rest).split_at_mut(n);
        copy_run(here, &store[first..first + n], f);
        rest = after;
    }
}

/// `values` (their total length) into `runs` of `store`, in order.
#[inline(always)]
pub(crate) fn write_runs<T: Copy, S: Copy>(
    runs: &[Run],
    values: &[T],
    store: &mut [S],
    f: impl Fn(T) -> S + Copy,
) {
    let mut rest = values;
    for r in runs {
        let (first, n) = (r.first as usize, r.len as usize);
        let (here, after) = rest.split_at(n);
        copy_run(&mut store[first..first + n], here, f);
        rest = after;
    }
}

/// Whether each of `values` lies within the bounds of its run.
#[inline(always)]
pub(crate) fn within_runs(runs: &[Run], values: &[f64]) -> bool {
    let mut rest = values;
    let mut ok = true;
    for r in runs {
        let (here, after) = rest.split_at(r.len as usize);
        for &x in here {
            ok &= r.lo <= x && x <= r.hi;
        }
        rest = after;
    }
    ok
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn copy_run_copies_every_length() {
        for n in 0..12 {
            let src: Vec<f64> = (0..n).map(|i| i as f64 + 0.5).collect();
            let mut dst = vec![0.0; n];
            copy_run(&mut dst, &src, |x| x);
            assert_eq!(dst, src);
            let mut bytes = vec![7u8; n];
            let bools: Vec<bool> = (0..n).map(|i| i % 2 == 0).collect();
            copy_run(&mut bytes, &bools, |b| b as u8);
            assert_eq!(bytes, bools.iter().map(|&b| b as u8).collect::<Vec<_>>());
        }
    }

    #[test]
    fn finite_bounds_refuse_what_the_range_check_refuses() {
        for (min, max) in [
            (f64::NEG_INFINITY, f64::INFINITY),
            (0.0, f64::INFINITY),
            (f64::NEG_INFINITY, 2.5),
            (-1.0, 1.0),
        ] {
            let (lo, hi) = (min.max(-f64::MAX), max.min(f64::MAX));
            for x in [
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                -f64::MAX,
                f64::MAX,
                -1.0,
                -0.0,
                0.0,
                1.0,
                2.5,
                3.0,
                1e300,
            ] {
                let declared = x.is_finite() && x >= min && x <= max;
                assert_eq!(lo <= x && x <= hi, declared, "{x} in [{min}, {max}]");
            }
        }
    }
}
