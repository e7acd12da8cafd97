//! The get and set calls of an FMI 3.0 instance: the value references checked against
//! the call's type family, the number of values against the arrays' sizes, each set
//! value against its variable's range or items and against what may be set in the
//! current state, all before anything is read or stored; the outputs brought up to
//! date when a computed variable is read.

use crate::description::{Access3, Fmi3Description, Fmi3Type, Fmi3Variable, TIME_VALUE_REFERENCE};
use crate::instance::{FmuState, Instance, Status};
use fmi_export::boundary::Guarded;
use fmi_model::{Model, Values};

impl<M: Model> Instance<M> {
    /// The variable of `vr`, checked to be of type `ty` (a family of get/set calls).
    #[inline]
    fn variable(
        &mut self,
        function: &str,
        vr: u32,
        family: Family,
    ) -> Result<&'static Fmi3Variable, Status> {
        match self.description.variable(vr) {
            Some(v) if family.accepts(v.ty) => Ok(v),
            other => Err(self.wrong_reference(function, vr, family, other)),
        }
    }

    #[cold]
    #[inline(never)]
    fn wrong_reference(
        &mut self,
        function: &str,
        vr: u32,
        family: Family,
        found: Option<&'static Fmi3Variable>,
    ) -> Status {
        let message = match found {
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

    /// Checks every value reference and the number of values; refreshes the outputs
    /// if one of them is computed. Returns the number of values.
    fn prepare_get(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<(), Status> {
        let mut computed = false;
        let mut needs = 0;
        let mut total = 0usize;
        for &vr in vrs {
            if family == Family::Float64 && vr == TIME_VALUE_REFERENCE {
                total += 1;
                continue;
            }
            let v = self.variable(function, vr, family)?;
            computed |= v.computed;
            needs |= self.description.access(vr).needs;
            total += v.len();
        }
        self.checked_get(function, vrs, (total, n_values), computed, needs)
    }

    /// The end of a get's checks: `total` values for the `n_values` given, and the
    /// output groups `needs` brought up to date if a variable read is `computed` (not
    /// before Initialization Mode).
    #[inline(always)]
    fn checked_get(
        &mut self,
        function: &str,
        vrs: &[u32],
        (total, n_values): (usize, usize),
        computed: bool,
        needs: u64,
    ) -> Result<(), Status> {
        if total != n_values {
            return Err(self.wrong_count(function, vrs.len(), total, n_values));
        }
        if computed {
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

    /// The hot path of the Float64 and Boolean gets: one [`Access3`] per value
    /// reference, checked first (type, count), then the outputs refreshed if one is
    /// computed. Other families take [`Instance::prepare_get`]. Inlined into each get,
    /// with `of_family` (a test of the access entry's type) known there.
    #[inline(always)]
    fn prepare_fast_get(
        &mut self,
        function: &str,
        family: Family,
        of_family: impl Fn(&Access3) -> bool,
        vrs: &[u32],
        n_values: usize,
    ) -> Result<(), Status> {
        let d = self.description;
        let mut total = 0usize;
        let mut computed = false;
        let mut needs = 0;
        for &vr in vrs {
            let a = d.access(vr);
            if !of_family(a) {
                return Err(self.wrong_reference(function, vr, family, d.variable(vr)));
            }
            total += a.len as usize;
            computed |= a.computed;
            needs |= a.needs;
        }
        self.checked_get(function, vrs, (total, n_values), computed, needs)
    }

    pub fn get_float64(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        let float64 = |a: &Access3| matches!(a.ty, Some(Fmi3Type::Float64));
        let f = "fmi3GetFloat64";
        if let Err(s) = self.prepare_fast_get(f, Family::Float64, float64, vrs, out.len()) {
            return s;
        }
        let (time, reals) = (self.session.core.time, &self.session.core.values.reals);
        gather(self.description, vrs, out, time, |e| reals[e]);
        Status::Ok
    }

    /// Int32 (FMI 2.0 Integers) and Int64 (enumerations) share the integer store.
    pub fn get_integers<T: From<i32>>(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        out: &mut [T],
    ) -> Status {
        if let Err(s) = self.prepare_get(function, family, vrs, out.len()) {
            return s;
        }
        let mut k = 0;
        for &vr in vrs {
            let v = self.description.variable(vr).expect("checked");
            for &e in &v.elements {
                out[k] = T::from(self.session.core.values.integers[e as usize]);
                k += 1;
            }
        }
        Status::Ok
    }

    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [u8]) -> Status {
        let boolean = |a: &Access3| matches!(a.ty, Some(Fmi3Type::Boolean));
        let f = "fmi3GetBoolean";
        if let Err(s) = self.prepare_fast_get(f, Family::Boolean, boolean, vrs, out.len()) {
            return s;
        }
        let booleans = &self.session.core.values.booleans;
        // The independent variable is Float64: never among a Boolean get's references.
        gather(self.description, vrs, out, 0, |e| booleans[e] as u8);
        Status::Ok
    }

    /// Checks that the variable may be set now.
    #[inline]
    fn check_settable(&mut self, function: &str, v: &'static Fmi3Variable) -> Result<(), Status> {
        let ok = match self.session.state {
            FmuState::Instantiated | FmuState::InitializationMode => v.settable_before_init,
            FmuState::StepMode | FmuState::EventMode => v.settable_after_init,
            // Between events only continuous inputs change (FMI 3.0, 3.2.1).
            FmuState::ContinuousTimeMode => {
                v.settable_after_init
                    && self.description.source(v).causality == fmi_model::Causality::Input
            }
            _ => false,
        };
        if ok {
            Ok(())
        } else {
            Err(self.not_settable(function, v))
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

    /// Checks the references, settability and count of a set, and each value with
    /// `check` (its variable, element index from 1, value), in one pass over the value
    /// references, before anything is stored.
    #[inline]
    fn prepare_set<T: Copy>(
        &mut self,
        function: &str,
        family: Family,
        vrs: &[u32],
        values: &[T],
        mut check: impl FnMut(&mut Self, &'static Fmi3Variable, usize, T) -> Result<(), Status>,
    ) -> Result<(), Status> {
        let mut k = 0usize;
        for &vr in vrs {
            let v = self.variable(function, vr, family)?;
            self.check_settable(function, v)?;
            let Some(xs) = values.get(k..k + v.len()) else {
                return Err(self.wrong_set_count(function, family, vrs, values.len()));
            };
            for (i, &x) in xs.iter().enumerate() {
                check(self, v, i + 1, x)?;
            }
            k += v.len();
        }
        if k != values.len() {
            return Err(self.wrong_set_count(function, family, vrs, values.len()));
        }
        Ok(())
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
        let d = self.description;
        // What may be set in this state, decided once for the call (check_settable's
        // rules on the access entries).
        let (before_init, after_init, inputs_only) = match self.session.state {
            FmuState::Instantiated | FmuState::InitializationMode => (true, false, false),
            FmuState::StepMode | FmuState::EventMode => (false, true, false),
            FmuState::ContinuousTimeMode => (false, true, true),
            _ => (false, false, false),
        };
        let mut k = 0usize;
        let (mut invalidates, mut tunes) = (0, false);
        for &vr in vrs {
            let a = d.access(vr);
            invalidates |= a.invalidates;
            tunes |= a.tunable;
            if !matches!(a.ty, Some(Fmi3Type::Float64)) || a.time {
                return self.wrong_reference(F, vr, Family::Float64, d.variable(vr));
            }
            let settable = (before_init && a.settable_before_init)
                || (after_init && a.settable_after_init && (a.input || !inputs_only));
            if !settable {
                let v = d.variable(vr).expect("a variable");
                return self.not_settable(F, v);
            }
            let len = a.len as usize;
            let Some(xs) = values.get(k..k + len) else {
                return self.wrong_set_count(F, Family::Float64, vrs, values.len());
            };
            for (i, &x) in xs.iter().enumerate() {
                if !(x.is_finite() && x >= a.min && x <= a.max) {
                    let v = d.variable(vr).expect("a variable");
                    return self.refuse_real(F, v, i + 1, x);
                }
            }
            k += len;
        }
        if k != values.len() {
            return self.wrong_set_count(F, Family::Float64, vrs, values.len());
        }
        if tunes && matches!(self.session.state, FmuState::StepMode | FmuState::EventMode) {
            // A tuning keeps the old values to put back if the model refuses it.
            let writes = vrs
                .iter()
                .flat_map(|&vr| d.elements_of(d.access(vr)))
                .zip(values)
                .map(|(&e, &x)| (e as usize, x));
            return self.commit(F, (invalidates, tunes), writes, |v| &mut v.reals);
        }
        // Inputs and parameters before initialization: stored in one plain pass (what
        // `Core::commit` does without a tuning).
        let reals = &mut self.session.core.values.reals;
        let mut rest = values;
        for &vr in vrs {
            let elements = d.elements_of(d.access(vr));
            let (here, after) = rest.split_at(elements.len());
            for (&e, &x) in elements.iter().zip(here) {
                reals[e as usize] = x;
            }
            rest = after;
        }
        self.session.core.stale |= invalidates;
        Status::Ok
    }

    /// The output groups a set of `vrs` makes stale, and whether it tunes a parameter.
    fn effect(&self, vrs: &[u32]) -> (u64, bool) {
        vrs.iter().fold((0, false), |(invalidates, tunes), &vr| {
            let a = self.description.access(vr);
            (invalidates | a.invalidates, tunes | a.tunable)
        })
    }

    /// Stores checked values ([`fmi_export::session::Session::commit`]).
    #[inline]
    fn commit<T: Copy>(
        &mut self,
        function: &str,
        (invalidates, tunes): (u64, bool),
        writes: impl Iterator<Item = (usize, T)> + Clone,
        slot: impl Fn(&mut Values) -> &mut Vec<T>,
    ) -> Status {
        self.session
            .commit(function, invalidates, tunes, writes, slot)
    }

    #[cold]
    #[inline(never)]
    fn refuse_real(&mut self, function: &str, v: &Fmi3Variable, i: usize, x: f64) -> Status {
        let name = Self::element_name(v, i);
        if !x.is_finite() {
            return self.fail(function, &format!("{name} = {x} is not a finite number"));
        }
        self.fail(
            function,
            &format!(
                "{name} = {x} is outside its declared range [{}, {}]",
                v.min, v.max
            ),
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
        let checked = self.prepare_set(function, family, vrs, values, |inst, v, i, x| {
            let x: i64 = x.into();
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
        if let Err(s) = checked {
            return s;
        }
        let d = self.description;
        let writes = vrs
            .iter()
            .flat_map(|&vr| d.elements_of(d.access(vr)))
            .zip(values)
            .map(|(&e, &x)| (e as usize, x.into() as i32));
        self.commit(function, self.effect(vrs), writes, |v| &mut v.integers)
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
        if let Err(s) = self.prepare_set(F, Family::Boolean, vrs, values, |_, _, _, _| Ok(())) {
            return s;
        }
        let d = self.description;
        let writes = vrs
            .iter()
            .flat_map(|&vr| d.elements_of(d.access(vr)))
            .zip(values)
            .map(|(&e, &x)| (e as usize, x != 0));
        self.commit(F, self.effect(vrs), writes, |v| &mut v.booleans)
    }

    /// A call of a type family no variable has: only the empty call succeeds.
    pub fn no_variables(&mut self, function: &str, vrs: &[u32], family: Family) -> Status {
        match vrs.first() {
            None => Status::Ok,
            Some(&vr) => match self.variable(function, vr, family) {
                Ok(_) => unreachable!("no variable is of this family"),
                Err(s) => s,
            },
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

/// Writes the values of the checked `vrs` into `out` (whose length is their count),
/// element after element: `time` for the independent variable, `element(e)` for the
/// FMI 2.0 element `e`.
#[inline(always)]
fn gather<T: Copy>(
    d: &Fmi3Description,
    vrs: &[u32],
    out: &mut [T],
    time: T,
    element: impl Fn(usize) -> T,
) {
    let mut rest = out;
    for &vr in vrs {
        let a = d.access(vr);
        let (here, after) = std::mem::take(&mut rest).split_at_mut(a.len as usize);
        if a.time {
            here.fill(time);
        } else {
            for (o, &e) in here.iter_mut().zip(d.elements_of(a)) {
                *o = element(e as usize);
            }
        }
        rest = after;
    }
}
