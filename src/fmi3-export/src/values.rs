//! The get and set calls of an FMI 3.0 instance: the value references checked against
//! the call's type family, the number of values against the arrays' sizes, each set
//! value against its variable's range or items and against what may be set in the
//! current state, all before anything is read or stored; the outputs brought up to
//! date when a computed variable is read.
//!
//! Each reference is checked with one entry of the instance's value table
//! ([`fmi_export::value_table`]): one test for "known, of this family and, for a set,
//! settable now"; a refusal goes to a cold path that finds out which rule was broken
//! and says so.

use crate::description::{Fmi3Type, Fmi3Variable, TIME_VALUE_REFERENCE};
use crate::instance::{FmuState, Instance, Status};
use fmi_export::boundary::Guarded;
use fmi_export::value_table::{
    copy_run, settable_now, Hot, Slot, BOOLEAN, COMPUTED, CONTIGUOUS, FLOAT64, INT32, INT64,
    TUNABLE,
};
use fmi_model::{Model, Values};

impl<M: Model> Instance<M> {
    #[cold]
    #[inline(never)]
    fn wrong_reference(&mut self, function: &str, vr: u32, family: Family) -> Status {
        let message = match self.description.variable(vr) {
            Some(v) => format!(
                "value reference {vr} is {} ({}), not a variable of this function ({})",
                v.name,
                type_name(v.ty),
                family.name()
            ),
            None if vr == TIME_VALUE_REFERENCE => {
                format!("value reference {vr} is the independent variable time (Float64, get only)")
            }
            None => format!("no variable has value reference {vr}"),
        };
        self.fail(function, &message)
    }

    /// Checks every value reference of a get (known, of `family`) and the number of
    /// values; refreshes the output groups they need if one of them is computed (not
    /// before Initialization Mode).
    #[inline(always)]
    fn checked_reads(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<(), Status> {
        let bit = 1 << family.index();
        let (mut total, mut needs, mut flags) = (0usize, 0u64, 0u8);
        for &vr in vrs {
            let s = self.table.slot(vr);
            if s.readable & bit == 0 {
                return Err(self.wrong_reference(function, vr, family));
            }
            total += s.len as usize;
            needs |= s.needs;
            flags |= s.flags;
        }
        if total != n_values {
            return Err(self.wrong_count(function, vrs.len(), total, n_values));
        }
        if flags & COMPUTED != 0 {
            if self.session.state == FmuState::Instantiated {
                return Err(self.not_computed_yet(function, vrs));
            }
            self.session.refresh(function, needs)?;
        }
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn not_computed_yet(&mut self, function: &str, vrs: &[u32]) -> Status {
        let names: Vec<&str> = vrs
            .iter()
            .filter_map(|&vr| self.description.variable(vr))
            .filter(|v| v.computed)
            .map(|v| v.name.as_str())
            .collect();
        self.fail(
            function,
            &format!(
                "{} computed only from Initialization Mode on (state 'Instantiated')",
                names.join(", ")
            ),
        )
    }

    #[cold]
    #[inline(never)]
    fn wrong_count(&mut self, function: &str, nvr: usize, total: usize, n_values: usize) -> Status {
        self.fail(
            function,
            &format!(
                "nValues = {n_values}, but the {nvr} value references hold {total} values (arrays count all their elements)"
            ),
        )
    }

    /// Writes the values of the checked `vrs` into `out` (whose length is their
    /// count), element after element: `time` for the independent variable,
    /// `f(store[e])` for the FMI 2.0 element `e`, a run of the store at once where the
    /// elements are one.
    #[inline(always)]
    fn gather<T: Copy, S: Copy>(
        &self,
        vrs: &[u32],
        out: &mut [T],
        time: T,
        store: &[S],
        f: impl Fn(S) -> T + Copy,
    ) {
        let d = self.description;
        let mut rest = out;
        for &vr in vrs {
            let s = self.table.slot(vr);
            let n = s.len as usize;
            let (here, after) = std::mem::take(&mut rest).split_at_mut(n);
            if s.flags & CONTIGUOUS != 0 {
                let first = s.first as usize;
                copy_run(here, &store[first..first + n], f);
            } else if vr == TIME_VALUE_REFERENCE {
                here.fill(time);
            } else {
                for (o, &e) in here.iter_mut().zip(d.elements_of(d.access(vr))) {
                    *o = f(store[e as usize]);
                }
            }
            rest = after;
        }
    }

    /// A get of reals or Booleans: references checked by the last call go the short
    /// way ([`fmi_export::session::Session::get_remembered`]), others are checked in
    /// full and remembered; `time` is the value of the independent variable.
    #[inline(always)]
    fn get_hot<T: Hot>(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        out: &mut [T],
        time: T,
    ) -> Status {
        if let Some(s) = self.session.get_remembered(function, &self.calls, vrs, out) {
            return s;
        }
        if let Err(s) = self.checked_reads(function, family, vrs, out.len()) {
            return s;
        }
        let store = T::store(&self.session.core.values);
        self.gather(vrs, out, time, store, T::read);
        self.calls.remember_get::<T>(&self.table, vrs);
        Status::Ok
    }

    pub fn get_float64(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        let time = self.session.core.time;
        self.get_hot("fmi3GetFloat64", Family::Float64, vrs, out, time)
    }

    /// Int32 (FMI 2.0 Integers) and Int64 (enumerations) share the integer store.
    pub fn get_integers<T: From<i32> + Copy>(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        if let Err(s) = self.checked_reads(function, family, vrs, out.len()) {
            return s;
        }
        let integers = &self.session.core.values.integers;
        // The independent variable is Float64: never among these references.
        self.gather(vrs, out, T::from(0), integers, T::from);
        Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [u8]) -> Status {
        self.get_hot("fmi3GetBoolean", Family::Boolean, vrs, out, 0)
    }

    /// A set's refusal of `vr`, which is not settable by a set of `family` now: not
    /// of the family (or unknown, or the independent variable), or of a causality and
    /// variability that cannot be set in this state.
    #[cold]
    #[inline(never)]
    fn refuse_set(&mut self, function: &str, vr: u32, family: Family) -> Status {
        let of_family = self.table.slot(vr).readable & 1 << family.index() != 0;
        match self.description.variable(vr) {
            Some(v) if of_family => self.not_settable(function, v),
            _ => self.wrong_reference(function, vr, family),
        }
    }

    #[cold]
    #[inline(never)]
    fn not_settable(&mut self, function: &str, v: &Fmi3Variable) -> Status {
        let s = self.description.source(v);
        let state = self.session.state.name();
        self.fail(
            function,
            &format!(
                "{} ({:?} {:?}) cannot be set in state '{state}'",
                v.name, s.causality, s.variability
            ),
        )
    }

    /// Checks the references (known, of `family`, settable now) and the count of a
    /// set, and each value with `check` (its slot, value reference, element index
    /// from 1, value), in one pass over the value references, before anything is
    /// stored. Returns the output groups the set makes stale and the union of the
    /// slots' flags.
    #[inline(always)]
    fn checked_writes<T: Copy>(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        values: &[T],
        check: impl Fn(&mut Self, &Slot, u32, usize, T) -> Result<(), Status>,
    ) -> Result<(u64, u8), Status> {
        let now = settable_now(self.session.state as u32, family.index());
        let (mut k, mut invalidates, mut flags) = (0usize, 0u64, 0u8);
        for &vr in vrs {
            let s = *self.table.slot(vr);
            if s.settable & now == 0 {
                return Err(self.refuse_set(function, vr, family));
            }
            invalidates |= s.invalidates;
            flags |= s.flags;
            let Some(xs) = values.get(k..k + s.len as usize) else {
                return Err(self.wrong_set_count(function, family, vrs, values.len()));
            };
            for (i, &x) in xs.iter().enumerate() {
                check(self, &s, vr, i + 1, x)?;
            }
            k += s.len as usize;
        }
        if k != values.len() {
            return Err(self.wrong_set_count(function, family, vrs, values.len()));
        }
        Ok((invalidates, flags))
    }

    #[cold]
    #[inline(never)]
    fn wrong_set_count(&mut self, function: &str, family: Family, vrs: &[u32], n: usize) -> Status {
        let total: usize = vrs
            .iter()
            .filter_map(|&vr| self.description.variable(vr))
            .filter(|v| family.accepts(v.ty))
            .map(|v| v.len())
            .sum();
        self.wrong_count(function, vrs.len(), total, n)
    }

    /// Stores the checked `values` of `vrs` in `slot`'s store as `f` converts them,
    /// and marks `invalidates` stale. A tuning (a tunable parameter set in Step or
    /// Event Mode) goes through [`fmi_export::session::Session::commit`], which
    /// hands the new values to the model and puts the old ones back if it refuses
    /// them; anything else is stored in one plain pass, a run at a time.
    #[inline(always)]
    fn store<T: Copy, S: Copy>(
        &mut self,
        function: &str,
        vrs: &[u32],
        values: &[T],
        (invalidates, flags): (u64, u8),
        slot: impl Fn(&mut Values) -> &mut Vec<S>,
        f: impl Fn(T) -> S + Copy,
    ) -> Status {
        let d = self.description;
        if flags & TUNABLE != 0
            && matches!(self.session.state, FmuState::StepMode | FmuState::EventMode)
        {
            let writes = vrs
                .iter()
                .flat_map(|&vr| d.elements_of(d.access(vr)))
                .zip(values)
                .map(|(&e, &x)| (e as usize, f(x)));
            return self
                .session
                .commit(function, invalidates, true, writes, slot);
        }
        let table = &self.table;
        let store = slot(&mut self.session.core.values);
        let mut rest = values;
        for &vr in vrs {
            let s = table.slot(vr);
            let n = s.len as usize;
            let (here, after) = rest.split_at(n);
            if s.flags & CONTIGUOUS != 0 {
                let first = s.first as usize;
                copy_run(&mut store[first..first + n], here, f);
            } else {
                for (&e, &x) in d.elements_of(d.access(vr)).iter().zip(here) {
                    store[e as usize] = f(x);
                }
            }
            rest = after;
        }
        self.session.core.stale |= invalidates;
        Status::Ok
    }

    /// [`Self::store`] for a hot set, whose references are remembered when it succeeds.
    #[inline(always)]
    fn store_remembered<T: Hot>(
        &mut self,
        function: &str,
        vrs: &[u32],
        values: &[T],
        effect: (u64, u8),
    ) -> Status {
        let status = self.store(function, vrs, values, effect, T::store_mut, T::write);
        if status == Status::Ok {
            self.calls.remember_set::<T>(&self.table, vrs);
        }
        status
    }

    /// The name of element `i` of `v` as a user writes it (`q[2]`, or the scalar's name).
    fn element_name(v: &Fmi3Variable, i: usize) -> String {
        match v.dimension {
            Some(_) => format!("{}[{i}]", v.name),
            None => v.name.clone(),
        }
    }

    /// All values are checked before any is stored, so a refused call changes nothing.
    pub fn set_float64(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        const F: &str = "fmi3SetFloat64";
        if self
            .session
            .set_remembered(&self.calls, FLOAT64, vrs, values)
        {
            return Status::Ok;
        }
        let checked = self.checked_writes(F, Family::Float64, vrs, values, |inst, s, vr, i, x| {
            if s.lo <= x && x <= s.hi {
                Ok(())
            } else {
                Err(inst.refuse_real(F, vr, i, x))
            }
        });
        match checked {
            Ok(effect) => self.store_remembered(F, vrs, values, effect),
            Err(s) => s,
        }
    }

    #[cold]
    #[inline(never)]
    fn refuse_real(&mut self, function: &str, vr: u32, i: usize, x: f64) -> Status {
        let v = self.description.variable(vr).expect("a checked reference");
        let name = Self::element_name(v, i);
        if !x.is_finite() {
            return self.fail(function, &format!("{name} = {x} is not a finite number"));
        }
        let (min, max) = (v.min, v.max);
        self.fail(
            function,
            &format!("{name} = {x} is outside its declared range [{min}, {max}]"),
        )
    }

    /// Int32 and Int64 (enumerations, whose values must be items of their type).
    pub fn set_integers<T: Copy + Into<i64>>(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        values: &[T],
    ) -> Status {
        let description = self.description;
        let checked = self.checked_writes(function, family, vrs, values, |inst, _, vr, i, x| {
            let x: i64 = x.into();
            let v = description.variable(vr).expect("a checked reference");
            let fits = match v.ty {
                Fmi3Type::Enumeration(t) => {
                    let e = description
                        .base
                        .enumeration(t)
                        .expect("enumeration types are checked when the description is built");
                    i32::try_from(x).is_ok_and(|x| e.contains(x))
                }
                _ => i32::try_from(x).is_ok(),
            };
            if fits {
                Ok(())
            } else {
                Err(inst.refuse_integer(function, v, i, x))
            }
        });
        match checked {
            Ok(effect) => self.store(
                function,
                vrs,
                values,
                effect,
                |v| &mut v.integers,
                |x| {
                    // Checked to fit above.
                    x.into() as i32
                },
            ),
            Err(s) => s,
        }
    }

    #[cold]
    #[inline(never)]
    fn refuse_integer(&mut self, function: &str, v: &Fmi3Variable, i: usize, x: i64) -> Status {
        let name = Self::element_name(v, i);
        let message = match v.ty {
            Fmi3Type::Enumeration(t) => {
                let items: Vec<String> = self
                    .description
                    .base
                    .enumeration(t)
                    .map(|e| {
                        e.items
                            .iter()
                            .enumerate()
                            .map(|(i, (n, _))| format!("{}={n}", i + 1))
                            .collect()
                    })
                    .unwrap_or_default();
                format!("{name} = {x} is not an item of {t} ({})", items.join(", "))
            }
            _ => format!("{name} = {x} does not fit a 32-bit integer"),
        };
        self.fail(function, &message)
    }

    /// Any non-zero byte is true, as in C.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[u8]) -> Status {
        const F: &str = "fmi3SetBoolean";
        if self
            .session
            .set_remembered(&self.calls, BOOLEAN, vrs, values)
        {
            return Status::Ok;
        }
        let any = |_: &mut Self, _: &Slot, _, _, _| Ok(());
        match self.checked_writes(F, Family::Boolean, vrs, values, any) {
            Ok(effect) => self.store_remembered(F, vrs, values, effect),
            Err(s) => s,
        }
    }

    /// A call of a type family no variable has: only the empty call succeeds.
    pub fn no_variables(&mut self, function: &str, vrs: &[u32], family: Family) -> Status {
        match vrs.first() {
            None => Status::Ok,
            Some(&vr) => self.wrong_reference(function, vr, family),
        }
    }
}

/// The get/set function families of FMI 3.0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    Float32,
    Float64,
    Int8,
    UInt8,
    Int16,
    UInt16,
    Int32,
    UInt32,
    /// fmi3GetInt64/fmi3SetInt64: Int64 variables and enumerations.
    Int64,
    UInt64,
    Boolean,
    String,
    Binary,
    Clock,
}

impl Family {
    /// The family's index in the value table ([`fmi_export::value_table`]); the families
    /// without variables share one that no slot has.
    #[inline(always)]
    const fn index(self) -> u32 {
        match self {
            Family::Float64 => FLOAT64,
            Family::Int32 => INT32,
            Family::Int64 => INT64,
            Family::Boolean => BOOLEAN,
            _ => 4,
        }
    }
    fn accepts(self, ty: Fmi3Type) -> bool {
        matches!(
            (self, ty),
            (Family::Float64, Fmi3Type::Float64)
                | (Family::Int32, Fmi3Type::Int32)
                | (Family::Int64, Fmi3Type::Enumeration(_))
                | (Family::Boolean, Fmi3Type::Boolean)
        )
    }
    fn name(self) -> &'static str {
        match self {
            Family::Float32 => "Float32",
            Family::Float64 => "Float64",
            Family::Int8 => "Int8",
            Family::UInt8 => "UInt8",
            Family::Int16 => "Int16",
            Family::UInt16 => "UInt16",
            Family::Int32 => "Int32",
            Family::UInt32 => "UInt32",
            Family::Int64 => "Int64 and Enumeration",
            Family::UInt64 => "UInt64",
            Family::Boolean => "Boolean",
            Family::String => "String",
            Family::Binary => "Binary",
            Family::Clock => "Clock",
        }
    }
}

fn type_name(ty: Fmi3Type) -> &'static str {
    match ty {
        Fmi3Type::Float64 => "Float64",
        Fmi3Type::Int32 => "Int32",
        Fmi3Type::Boolean => "Boolean",
        Fmi3Type::Enumeration(_) => "Enumeration, read and written with fmi3GetInt64/fmi3SetInt64",
    }
}
