//! What the hot get and set calls check of each value reference, for both FMI
//! versions, folded into one small entry ([`Slot`]) built once per instance from the
//! version's description, so that a call checks a reference with one table load and
//! one bit test; and what a call remembers of the references it checked last
//! ([`Checked`]), so that the next call with the same references (a master passes the
//! same arrays every step) checks only what depends on the call itself.
//!
//! - `readable`: one bit per get/set family the variable belongs to (none for an
//!   unused value reference), so "known and of this family" is one test;
//! - `settable`: per family, the states in which a set may change it (each version's
//!   rules: parameters and inputs before initialization, tunable ones and inputs
//!   after it, continuous inputs only in Continuous-Time Mode), so "known, of this
//!   family and settable now" is one test against the call's family-shifted state bit
//!   ([`settable_now`]);
//! - the range as two finite bounds (`lo`, `hi`): `lo <= x && x <= hi` refuses exactly
//!   what "finite and within [min, max]" refuses (an undeclared bound is the largest
//!   finite double, which rejects the infinities; NaN fails every comparison);
//! - where the values are: one run of the store (`first`, `len`), which a get or set
//!   moves at once instead of one index per element.
//!
//! FMI 3.0 has one table for all its families (its value references are one space);
//! FMI 2.0 one table per store (Real, Integer, Boolean: each has its own value
//! references), whose slots are all of family [`FLOAT64`] (index 0), so that its
//! states, up to ten bits, fit the mask unshifted.
//!
//! A refused reference goes to the version's cold paths, which find out which rule it
//! broke and log the message.

use crate::boundary::Status;
use crate::description::Description;
use crate::session::{Session, StateMachine};
use fmi_model::variables::{Causality, Store, Values, Variability};
use fmi_model::Model;

/// `flags`: a variable the model computes (a read may need the outputs refreshed, and
/// none exists before Initialization Mode).
pub const COMPUTED: u8 = 1;
/// `flags`: a tunable parameter (a set after initialization goes through `Model::tune`).
pub const TUNABLE: u8 = 2;
/// `flags`: the elements are one run of the store, starting at `first`.
pub const CONTIGUOUS: u8 = 4;

/// The index in [`Slot::readable`] and [`Slot::settable`] of the family of the
/// Float64 calls (and of every FMI 2.0 table), the Int32 ones, the Int64 ones
/// (enumerations) and the Boolean ones (the families the models' variables have).
pub const FLOAT64: u32 = 0;
pub const INT32: u32 = 1;
pub const INT64: u32 = 2;
pub const BOOLEAN: u32 = 3;

/// The states of `S` (as bits) in which a variable may be set: before initialization
/// (Instantiated, Initialization Mode), after it (step complete or Step Mode, Event
/// Mode) and between events (Continuous-Time Mode), as each version decides the three
/// for the variable. The one rule of both versions' tables and of FMI 2.0's full check.
pub fn settable_states<S: StateMachine>(
    before_init: bool,
    after_init: bool,
    between_events: bool,
) -> u32 {
    let mut states = 0;
    if before_init {
        states |= S::INSTANTIATED.bits() | S::INITIALIZATION_MODE.bits();
    }
    if after_init {
        states |= S::STEPPING.bits() | S::EVENT_MODE.bits();
    }
    if between_events {
        states |= S::CONTINUOUS_TIME_MODE.bits();
    }
    states
}

/// An FMI 2.0 variable settable between events: a continuous input (FMI 2.0, 3.2.3).
pub fn continuous_input(v: &fmi_model::Variable) -> bool {
    v.causality == Causality::Input && v.variability == Variability::Continuous
}

/// The checks and the place of one value reference (see the module documentation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slot {
    /// The output groups a read needs current.
    pub needs: u64,
    /// The output groups a set makes stale.
    pub invalidates: u64,
    /// The range of a real as finite bounds.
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
    /// The slot of an unknown value reference: every check refuses it.
    pub const UNUSED: Slot = Slot {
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

    /// The finite bounds of the declared range [`min`, `max`] (infinite when not
    /// declared).
    pub fn bounds(min: f64, max: f64) -> (f64, f64) {
        (min.max(-f64::MAX), max.min(f64::MAX))
    }
}

/// The mask of the states `states` (bits of the state machine) for [`Slot::settable`]
/// of a variable of `family`. Several families share the mask only when every state
/// is a bit of a byte (FMI 3.0); FMI 2.0's tables are of family 0.
pub fn family_states(states: u32, family: u32) -> u32 {
    assert!(
        family == 0 || states < 256,
        "the states of a table of several families are bits of a byte"
    );
    states << (8 * family)
}

/// The flags of a variable: computed, tunable, one run of the store.
pub fn flags(computed: bool, tunable: bool, contiguous: bool) -> u8 {
    (computed as u8 * COMPUTED) | (tunable as u8 * TUNABLE) | (contiguous as u8 * CONTIGUOUS)
}

/// One slot per value reference of a description (one store's, for FMI 2.0).
pub struct ValueTable {
    slots: Vec<Slot>,
}

impl ValueTable {
    /// The table whose value reference `vr` has `slots[vr]`.
    pub fn new(slots: Vec<Slot>) -> Self {
        ValueTable { slots }
    }

    /// The FMI 2.0 table of `store` of `d` under the state machine `S`: every value
    /// reference a scalar, its own run of the store; settable before initialization
    /// (Instantiated, initialization mode), after it (step complete, Event Mode), and
    /// in Continuous-Time Mode if a continuous input (FMI 2.0, 3.2.3).
    pub fn of_store<S: StateMachine>(d: &Description, store: Store) -> Self {
        let n = match store {
            Store::Real => d.start_values.reals.len(),
            Store::Integer => d.start_values.integers.len(),
            Store::Boolean => d.start_values.booleans.len(),
        };
        let slot = |vr: u32| {
            let Some(a) = d.access(store, vr) else {
                return Slot::UNUSED;
            };
            let v = &d.definition.variables[a.variable as usize];
            let states = settable_states::<S>(
                a.settable_before_init,
                a.settable_after_init,
                continuous_input(v),
            );
            let (lo, hi) = Slot::bounds(a.min, a.max);
            Slot {
                needs: a.needs,
                invalidates: a.invalidates,
                lo,
                hi,
                first: vr,
                len: 1,
                settable: family_states(states, FLOAT64),
                readable: 1 << FLOAT64,
                flags: flags(a.computed, a.tunable, true),
            }
        };
        let n = u32::try_from(n).expect("fewer than 2^32 value references");
        ValueTable::new((0..n).map(slot).collect())
    }

    /// The slot of `vr` (an unused one, which every check refuses, for an unknown one).
    #[inline(always)]
    pub fn slot(&self, vr: u32) -> &Slot {
        self.slots.get(vr as usize).unwrap_or(&Slot::UNUSED)
    }
}

/// The most value references, and runs of the store, a [`Checked`] call holds.
pub const REMEMBERED: usize = 16;

/// A run of the store a checked call moves: `len` values from index `first`, each
/// set value within [`lo`, `hi`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Run {
    pub first: u32,
    pub len: u32,
    pub lo: f64,
    pub hi: f64,
}

/// What the full check of one call's value references found, kept for the next call
/// with the same references: the number of values, the output groups to refresh or
/// make stale, the union of the flags, the states in which every reference is
/// settable, and the runs of the store the values go to or come from, adjacent runs
/// with the same bounds merged. A call whose references equal these, one by one,
/// needs no table lookup per reference; what depends on the call itself (its count,
/// the state, each value) is checked every time, and anything refused is checked
/// again in full, so the refusal is the one the full check makes.
#[derive(Clone, Copy, Debug, Default)]
pub struct Checked {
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

impl Checked {
    /// Whether `vrs` are the references held, one by one.
    #[inline(always)]
    pub fn holds(&self, vrs: &[u32]) -> bool {
        vrs.len() == self.count && vrs.iter().zip(&self.vrs).all(|(a, b)| a == b)
    }

    /// The runs of the store, in the order of the references.
    #[inline(always)]
    pub fn runs(&self) -> &[Run] {
        &self.run[..self.runs]
    }

    /// Remembers `vrs`, which passed the full check, with what their slots say;
    /// forgets instead when they do not fit (too many, not runs of the store: the
    /// independent variable, elements scattered in the store).
    pub fn remember(&mut self, table: &ValueTable, vrs: &[u32]) {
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
pub fn settable_now(state: u32, family: u32) -> u32 {
    state << (8 * family)
}

/// The calls of an instance that remember their last checked references: the hot
/// gets and sets of a co-simulation step, indexed by [`Hot::CALL`] (reals, Booleans).
#[derive(Clone, Copy, Debug, Default)]
pub struct Calls {
    pub get: [Checked; 2],
    pub set: [Checked; 2],
}

impl Calls {
    /// Remembers the references of a get of `T` that passed the full check.
    pub fn remember_get<T: Hot>(&mut self, table: &ValueTable, vrs: &[u32]) {
        self.get[T::CALL].remember(table, vrs);
    }
    /// Remembers the references of a set of `T` that passed the full check.
    pub fn remember_set<T: Hot>(&mut self, table: &ValueTable, vrs: &[u32]) {
        self.set[T::CALL].remember(table, vrs);
    }
}

/// A type of the values of a hot get or set as the C ABI passes them: a real
/// (`f64`), an FMI 2.0 Boolean (a C `int`) or an FMI 3.0 Boolean (a byte); the store
/// of [`Values`] it lives in, how it converts, and what a set checks of each value.
pub trait Hot: Copy {
    type Stored: Copy;
    /// The index of its calls in [`Calls`].
    const CALL: usize;
    fn store(v: &Values) -> &Vec<Self::Stored>;
    fn store_mut(v: &mut Values) -> &mut Vec<Self::Stored>;
    fn read(s: Self::Stored) -> Self;
    fn write(self) -> Self::Stored;
    /// Whether each of `values` may be set in its run (a real within its bounds).
    fn within(runs: &[Run], values: &[Self]) -> bool;
}

/// The [`Hot`] types: `type => stored, store, call, |stored| read, |value| write,
/// within;` (any non-zero Boolean is true, as in C).
macro_rules! hot {
    ($($t:ty => $stored:ty, $field:ident, $call:literal, |$s:ident| $read:expr,
        |$x:ident| $write:expr, $within:expr;)*) => {$(
        impl Hot for $t {
            type Stored = $stored;
            const CALL: usize = $call;
            #[inline(always)]
            fn store(v: &Values) -> &Vec<$stored> {
                &v.$field
            }
            #[inline(always)]
            fn store_mut(v: &mut Values) -> &mut Vec<$stored> {
                &mut v.$field
            }
            #[inline(always)]
            fn read($s: $stored) -> $t {
                $read
            }
            #[inline(always)]
            fn write(self) -> $stored {
                let $x = self;
                $write
            }
            #[inline(always)]
            fn within(runs: &[Run], values: &[$t]) -> bool {
                ($within)(runs, values)
            }
        }
    )*};
}
hot! {
    f64 => f64, reals, 0, |s| s, |x| x, within_runs;
    i32 => bool, booleans, 1, |s| s as i32, |x| x != 0, |_, _| true;
    u8 => bool, booleans, 1, |s| s as u8, |x| x != 0, |_, _| true;
}

/// Copies `src` into `dst` as `f` converts each value (the shorter length, which is
/// the length of both: the callers split them so). The runs are short (one element
/// per joint, or two such arrays): lengths up to 8 are copied as fixed-size arrays
/// rather than by a call of `memcpy`, which costs more than such a copy. Nothing here
/// can panic: a length that is not the expected one falls back to the plain loop.
#[inline(always)]
pub fn copy_run<T: Copy, U: Copy>(dst: &mut [T], src: &[U], f: impl Fn(U) -> T) {
    debug_assert_eq!(dst.len(), src.len(), "copy_run: runs of equal length");
    #[inline(always)]
    fn fixed<T: Copy, U: Copy, const N: usize>(dst: &mut [T], src: &[U], f: impl Fn(U) -> T) {
        match (dst.first_chunk_mut::<N>(), src.first_chunk::<N>()) {
            (Some(d), Some(s)) => {
                for i in 0..N {
                    d[i] = f(s[i]);
                }
            }
            _ => plain(dst, src, f),
        }
    }
    #[inline(always)]
    fn plain<T: Copy, U: Copy>(dst: &mut [T], src: &[U], f: impl Fn(U) -> T) {
        for (d, &s) in dst.iter_mut().zip(src) {
            *d = f(s);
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
        _ => plain(dst, src, f),
    }
}

/// The values of `runs` of `store` into `out` (their total length), in order.
#[inline(always)]
fn read_runs<T: Copy, S: Copy>(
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
fn write_runs<T: Copy, S: Copy>(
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
fn within_runs(runs: &[Run], values: &[f64]) -> bool {
    let mut rest = values;
    let mut ok = true;
    for r in runs {
        let (here, after) = rest.split_at(r.len as usize);
        // `&`, not `&&`: no branch per value.
        for &x in here {
            ok &= (r.lo <= x) & (x <= r.hi);
        }
        rest = after;
    }
    ok
}

/// The short way of the hot gets and sets, the same for both versions: a call whose
/// value references are those `c` remembers.
impl<M: Model, S: StateMachine> Session<M, S> {
    /// A get of the references `calls` holds for `T` into `out`: what depends on the
    /// call (the count, computed values not before Initialization Mode) checked, the
    /// outputs refreshed, the runs of the store copied. `None` when the call is not one
    /// `calls` answers: the full check takes it.
    #[inline(always)]
    pub fn get_remembered<T: Hot>(
        &mut self,
        function: &str,
        calls: &Calls,
        vrs: &[u32],
        out: &mut [T],
    ) -> Option<Status> {
        let c = &calls.get[T::CALL];
        let computed = c.flags & COMPUTED != 0;
        if !(c.holds(vrs) && c.total == out.len() && !(computed && self.state == S::INSTANTIATED)) {
            return None;
        }
        if computed {
            if let Err(s) = self.refresh(function, c.needs) {
                return Some(s);
            }
        }
        read_runs(c.runs(), out, T::store(&self.core.values), T::read);
        Some(Status::Ok)
    }

    /// A set of `values` to the references `calls` holds for `T`, of `family`:
    /// settable in this state, the count right, no tuning (which the full path hands to
    /// the model), each value as [`Hot::within`] says; then stored in the runs of the
    /// store and the groups they feed marked stale. False when the call is not one
    /// `calls` answers (nothing is stored): the full check takes it.
    #[inline(always)]
    pub fn set_remembered<T: Hot>(
        &mut self,
        calls: &Calls,
        family: u32,
        vrs: &[u32],
        values: &[T],
    ) -> bool {
        let c = &calls.set[T::CALL];
        let ok = c.holds(vrs)
            && c.settable & settable_now(self.state.bits(), family) != 0
            && c.total == values.len()
            && c.flags & TUNABLE == 0
            && T::within(c.runs(), values);
        if ok {
            write_runs(
                c.runs(),
                values,
                T::store_mut(&mut self.core.values),
                T::write,
            );
            self.core.stale |= c.invalidates;
        }
        ok
    }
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
            let (lo, hi) = Slot::bounds(min, max);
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

    #[test]
    fn remembered_runs_merge_adjacent_references_with_the_same_bounds() {
        let scalar = |first, lo| Slot {
            first,
            len: 1,
            lo,
            hi: 1.0,
            settable: 1,
            readable: 1,
            flags: CONTIGUOUS,
            ..Slot::UNUSED
        };
        let table = ValueTable::new(vec![
            scalar(0, -1.0),
            scalar(1, -1.0),
            scalar(2, 0.0),
            scalar(3, 0.0),
            Slot::UNUSED,
        ]);
        let mut c = Checked::default();
        c.remember(&table, &[0, 1, 2, 3]);
        assert!(c.holds(&[0, 1, 2, 3]) && !c.holds(&[0, 1, 2]) && !c.holds(&[0, 1, 3, 2]));
        assert_eq!(c.total, 4);
        assert_eq!(c.runs().len(), 2);
        // An unknown reference is not remembered: the full check refuses it each time.
        c.remember(&table, &[0, 4]);
        assert!(!c.holds(&[0, 4]));
    }
}
