//! Typed handles: how a model reads and writes its own variables.
//!
//! A model declares its variables once, one line each, with [`crate::model_variables!`]:
//! the macro writes the variable table (the one source of the model description) and a
//! struct of handles, one field per variable, whose value references it assigns in
//! declaration order. The model reads `values.get(V.q)` and writes
//! `values.set(V.tau, x)`: no lookup by name on the hot path, and a misspelt variable,
//! or a Boolean read as a Real, does not compile. Enumerations are Rust enums
//! implementing [`Enumeration`] (declared with [`crate::enumeration!`]), read with
//! [`Values::item`].

use crate::variables::{EnumerationType, Start, Store, Values, VarType, Variability, Variable};
use std::marker::PhantomData;

/// The kind of a Real variable (`f64`).
#[derive(Clone, Copy, Debug)]
pub enum Real {}
/// The kind of an Integer variable (`i32`).
#[derive(Clone, Copy, Debug)]
pub enum Integer {}
/// The kind of a Boolean variable (`bool`).
#[derive(Clone, Copy, Debug)]
pub enum Boolean {}

/// What a variable's kind decides: its store, its type element and its start values.
pub trait Kind: 'static {
    /// The Rust type of its values (an enumeration's own type for enumerations).
    type Value: Copy;
    const STORE: Store;
    fn var_type() -> VarType;
    fn start(value: Self::Value) -> Start;
    /// The enumeration type a variable of this kind refers to.
    fn enumeration() -> Option<EnumerationType> {
        None
    }
}

/// The scalar kinds: their value type, store, type element and start value.
macro_rules! scalar_kind {
    ($($kind:ident: $value:ty, $var_type:expr, $start:path;)*) => {$(
        impl Kind for $kind {
            type Value = $value;
            const STORE: Store = Store::$kind;
            fn var_type() -> VarType {
                $var_type
            }
            fn start(value: $value) -> Start {
                $start(value)
            }
        }
    )*};
}

scalar_kind! {
    Real: f64, VarType::Real { unit: None, display_unit: None, min: None, max: None }, Start::Real;
    Integer: i32, VarType::Integer, Start::Integer;
    Boolean: bool, VarType::Boolean, Start::Boolean;
}

/// An FMI enumeration type as a Rust enum: its name, description and items (values
/// 1, 2, ... in the order of [`Enumeration::ITEMS`]). [`crate::enumeration!`] declares
/// the enum and implements it.
pub trait Enumeration: Copy + PartialEq + std::fmt::Debug + 'static {
    /// The type's name in the model description (`declaredType`).
    const NAME: &'static str;
    const DESCRIPTION: &'static str;
    /// Every item with its FMI name and description, in FMI order.
    const ITEMS: &'static [(Self, &'static str, &'static str)];

    /// The FMI value of the item (1 for the first).
    fn value(self) -> i32 {
        Self::ITEMS
            .iter()
            .position(|(item, _, _)| *item == self)
            .map_or(0, |k| k as i32 + 1)
    }
    /// The item with this FMI value.
    fn from_value(value: i32) -> Option<Self> {
        let k = usize::try_from(value).ok()?.checked_sub(1)?;
        Self::ITEMS.get(k).map(|(item, _, _)| *item)
    }
    /// The item's FMI name.
    fn fmi_name(self) -> &'static str {
        Self::ITEMS
            .iter()
            .find(|(item, _, _)| *item == self)
            .map_or("", |(_, name, _)| name)
    }
    /// The TypeDefinitions entry.
    fn enumeration_type() -> EnumerationType {
        EnumerationType {
            name: Self::NAME,
            description: Self::DESCRIPTION,
            items: Self::ITEMS.iter().map(|(_, n, d)| (*n, *d)).collect(),
        }
    }
}

impl<E: Enumeration> Kind for E {
    type Value = E;
    /// Enumerations travel through fmi2GetInteger/fmi2SetInteger.
    const STORE: Store = Store::Integer;
    fn var_type() -> VarType {
        VarType::Enumeration(E::NAME)
    }
    fn start(value: E) -> Start {
        Start::Integer(value.value())
    }
    fn enumeration() -> Option<EnumerationType> {
        Some(E::enumeration_type())
    }
}

/// The handle of one variable of kind `K`: its value reference in the store of `K`.
/// Made only by [`crate::model_variables!`] (and [`Var::at`] for the layer's tests).
pub struct Var<K> {
    vr: u32,
    kind: PhantomData<fn() -> K>,
}

impl<K> Clone for Var<K> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<K> Copy for Var<K> {}
impl<K> PartialEq for Var<K> {
    fn eq(&self, other: &Self) -> bool {
        self.vr == other.vr
    }
}
impl<K> Eq for Var<K> {}
impl<K> std::fmt::Debug for Var<K> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Var({})", self.vr)
    }
}

impl<K> Var<K> {
    /// The handle of value reference `vr`.
    pub const fn at(vr: u32) -> Self {
        Var {
            vr,
            kind: PhantomData,
        }
    }
    pub const fn value_reference(self) -> u32 {
        self.vr
    }
}

impl<K: Kind> Var<K> {
    /// The handle without its kind, for lists of variables of several kinds.
    pub fn any(self) -> AnyVar {
        AnyVar {
            store: K::STORE,
            vr: self.vr,
        }
    }
}

/// A variable of any kind: its store and value reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AnyVar {
    pub store: Store,
    pub vr: u32,
}

impl AnyVar {
    /// Whether `v` is this variable.
    pub fn is(&self, v: &Variable) -> bool {
        v.store() == self.store && v.value_reference == self.vr
    }
}

/// `n` handles of kind `K` from value reference `first` on (the elements of a vector).
pub const fn consecutive<K, const N: usize>(first: u32) -> [Var<K>; N] {
    let mut handles = [Var::at(first); N];
    let mut i = 0;
    while i < N {
        handles[i] = Var::at(first + i as u32);
        i += 1;
    }
    handles
}

/// Refuses (at compile time, in the constant the handles are) value references used
/// twice in one store: `(store, first, count)` per declaration.
///
/// So a value reference used twice in one store does not compile:
///
/// ```compile_fail
/// fmi_model::model_variables! {
///     struct Clash {
///         a: fmi_model::Real = input(0.0).describe("a"),
///         b @ 0: fmi_model::Real = input(0.0).describe("b"),
///     }
/// }
/// const _: Clash = Clash::HANDLES;
/// ```
///
/// while distinct ones do:
///
/// ```
/// fmi_model::model_variables! {
///     struct NoClash {
///         a: fmi_model::Real = input(0.0).describe("a"),
///         b @ 1: fmi_model::Real = input(0.0).describe("b"),
///     }
/// }
/// const H: NoClash = NoClash::HANDLES;
/// assert_eq!(H.b.value_reference(), 1);
/// ```
pub const fn check_disjoint(ranges: &[(Store, u32, usize)]) {
    let mut a = 0;
    while a < ranges.len() {
        let mut b = a + 1;
        while b < ranges.len() {
            let (sa, fa, na) = ranges[a];
            let (sb, fb, nb) = ranges[b];
            if sa as u8 == sb as u8 && fa < fb + nb as u32 && fb < fa + na as u32 {
                panic!("two variables of one type share a value reference");
            }
            b += 1;
        }
        a += 1;
    }
}

/// What [`Values::get`] reads: a handle or an array of handles.
pub trait Read: Copy {
    type Value;
    fn read(self, values: &Values) -> Self::Value;
}

/// What [`Values::set`] writes: a handle or an array of handles.
pub trait Write: Copy {
    type Value;
    fn write(self, values: &mut Values, value: Self::Value);
}

impl Read for Var<Real> {
    type Value = f64;
    #[inline]
    fn read(self, values: &Values) -> f64 {
        values.real(self.vr)
    }
}
impl Read for Var<Integer> {
    type Value = i32;
    #[inline]
    fn read(self, values: &Values) -> i32 {
        values.integer(self.vr)
    }
}
impl Read for Var<Boolean> {
    type Value = bool;
    #[inline]
    fn read(self, values: &Values) -> bool {
        values.boolean(self.vr)
    }
}
impl<H: Read, const N: usize> Read for [H; N] {
    type Value = [H::Value; N];
    #[inline]
    fn read(self, values: &Values) -> Self::Value {
        self.map(|h| h.read(values))
    }
}

impl Write for Var<Real> {
    type Value = f64;
    #[inline]
    fn write(self, values: &mut Values, value: f64) {
        values.set_real(self.vr, value);
    }
}
impl Write for Var<Boolean> {
    type Value = bool;
    #[inline]
    fn write(self, values: &mut Values, value: bool) {
        values.set_boolean(self.vr, value);
    }
}
impl<H: Write, const N: usize> Write for [H; N] {
    type Value = [H::Value; N];
    #[inline]
    fn write(self, values: &mut Values, value: Self::Value) {
        for (h, x) in self.into_iter().zip(value) {
            h.write(values, x);
        }
    }
}

/// An enumeration variable holds a value that is not one of its items. The layer
/// refuses such values on every set and checks the start values, so this names a
/// defect, reported as an error rather than a panic.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InvalidItem {
    pub type_name: &'static str,
    pub value: i32,
}

impl std::fmt::Display for InvalidItem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} is not an item of {}", self.value, self.type_name)
    }
}

impl Values {
    /// The value of a variable (or of a vector of them).
    #[inline]
    pub fn get<H: Read>(&self, handle: H) -> H::Value {
        handle.read(self)
    }
    /// Writes a variable (or a vector of them).
    #[inline]
    pub fn set<H: Write>(&mut self, handle: H, value: H::Value) {
        handle.write(self, value);
    }
    /// The item an enumeration variable holds.
    #[inline]
    pub fn item<E: Enumeration>(&self, handle: Var<E>) -> Result<E, InvalidItem> {
        let value = self.integer(handle.vr);
        E::from_value(value).ok_or(InvalidItem {
            type_name: E::NAME,
            value,
        })
    }
}

/// One variable being declared ([`crate::model_variables!`] makes one per scalar and
/// applies the declaration's attributes to it): a [`Variable`] whose start values
/// have the kind's type and whose dependencies are handles.
pub struct Declaration<K> {
    variable: Variable,
    /// The element's index (1, 2, ...) in its vector; `None` for a scalar.
    index: Option<usize>,
    dependencies: Option<Vec<AnyVar>>,
    kind: PhantomData<fn() -> K>,
}

impl<K: Kind> Declaration<K> {
    pub fn new(name: String, handle: Var<K>, index: Option<usize>) -> Self {
        let mut variable = Variable::new(name, handle.vr, K::var_type());
        if K::STORE != Store::Real {
            variable.variability = Variability::Discrete;
        }
        Declaration {
            variable,
            index,
            dependencies: None,
            kind: PhantomData,
        }
    }
    /// An input with its start value.
    pub fn input(mut self, start: K::Value) -> Self {
        self.variable = self.variable.input(K::start(start));
        self
    }
    /// A parameter (fixed unless [`Declaration::tunable`]) with its start value.
    pub fn parameter(mut self, start: K::Value) -> Self {
        let tunable = self.variable.variability == Variability::Tunable;
        self.variable = self.variable.parameter(K::start(start));
        if tunable {
            self.variable = self.variable.tunable();
        }
        self
    }
    /// A parameter whose elements start at `starts[i - 1]` (a vector's declaration);
    /// an element without a start value is refused by `Description::new` (fmi-export).
    pub fn parameter_each(mut self, starts: &[K::Value]) -> Self {
        let start = self
            .index
            .and_then(|i| starts.get(i.checked_sub(1)?))
            .copied();
        let tunable = self.variable.variability == Variability::Tunable;
        self.variable = self.variable.parameter(Start::Real(0.0));
        self.variable.start = start.map(K::start);
        if tunable {
            self.variable = self.variable.tunable();
        }
        self
    }
    /// An output computed in output `group`; it depends on everything until
    /// [`Declaration::depends_on`] says on what.
    pub fn output(mut self, group: u8) -> Self {
        self.variable = self.variable.output(Vec::<String>::new()).in_group(group);
        self.variable.dependencies = None;
        self
    }
    /// The inputs and parameters an output depends on directly; `of` gets the
    /// element's index (1, 2, ...; 0 for a scalar).
    pub fn depends_on(mut self, of: impl FnOnce(usize) -> Vec<AnyVar>) -> Self {
        self.dependencies = Some(of(self.index.unwrap_or(0)));
        self
    }
    pub fn tunable(mut self) -> Self {
        self.variable = self.variable.tunable();
        self
    }
    pub fn variability(mut self, variability: Variability) -> Self {
        self.variable = self.variable.variability(variability);
        self
    }
    /// The description; in a vector's declaration `{i}` stands for the element's index.
    pub fn describe(mut self, text: &str) -> Self {
        self.variable.description = match self.index {
            Some(i) => text.replace("{i}", &i.to_string()),
            None => text.to_string(),
        };
        self
    }
    /// The variable, and the handles of what it depends on (named by
    /// [`resolve_dependencies`] once every variable is declared).
    pub fn done(self) -> (Variable, Option<Vec<AnyVar>>) {
        (self.variable, self.dependencies)
    }
}

impl Declaration<Real> {
    pub fn unit(mut self, unit: &'static str) -> Self {
        self.variable = self.variable.unit(unit);
        self
    }
    pub fn display_unit(mut self, display: &'static str) -> Self {
        self.variable = self.variable.display_unit(display);
        self
    }
    /// Declared bounds: values outside them are refused, never clamped.
    pub fn min(mut self, min: f64) -> Self {
        if let VarType::Real { min: m, .. } = &mut self.variable.ty {
            *m = Some(min);
        }
        self
    }
    pub fn max(mut self, max: f64) -> Self {
        if let VarType::Real { max: m, .. } = &mut self.variable.ty {
            *m = Some(max);
        }
        self
    }
}

/// The variables with their dependencies named. A handle that names no declared
/// variable (another model's) becomes a name no variable has, which
/// `Description::new` (fmi-export) refuses.
pub fn resolve_dependencies(declared: Vec<(Variable, Option<Vec<AnyVar>>)>) -> Vec<Variable> {
    let name_of = |h: &AnyVar| {
        declared.iter().find(|(v, _)| h.is(v)).map_or_else(
            || format!("<no variable {:?} {}>", h.store, h.vr),
            |(v, _)| v.name.clone(),
        )
    };
    let named: Vec<Option<Vec<String>>> = declared
        .iter()
        .map(|(_, deps)| deps.as_ref().map(|d| d.iter().map(name_of).collect()))
        .collect();
    declared
        .into_iter()
        .zip(named)
        .map(|((mut v, _), deps)| {
            if deps.is_some() {
                v.dependencies = deps;
            }
            v
        })
        .collect()
}

/// The enumeration types the variables use, in the order of their first use.
pub fn push_enumeration(types: &mut Vec<EnumerationType>, t: Option<EnumerationType>) {
    if let Some(t) = t {
        if !types.iter().any(|x| x.name == t.name) {
            types.push(t);
        }
    }
}

/// Handles that can stand in a list of variables of several kinds ([`crate::vars!`]):
/// a handle, a vector of them, a record of [`crate::model_variables!`].
pub trait Vars {
    fn extend_into(self, out: &mut Vec<AnyVar>);
}

impl<K: Kind> Vars for Var<K> {
    fn extend_into(self, out: &mut Vec<AnyVar>) {
        out.push(self.any());
    }
}
impl Vars for AnyVar {
    fn extend_into(self, out: &mut Vec<AnyVar>) {
        out.push(self);
    }
}
impl<V: Vars, const N: usize> Vars for [V; N] {
    fn extend_into(self, out: &mut Vec<AnyVar>) {
        for v in self {
            v.extend_into(out);
        }
    }
}
impl Vars for Vec<AnyVar> {
    fn extend_into(mut self, out: &mut Vec<AnyVar>) {
        out.append(&mut self);
    }
}

/// A list of variables of several kinds: `vars![V.tau, V.uncertainty, V.fault]`.
#[macro_export]
macro_rules! vars {
    () => { ::std::vec::Vec::<$crate::AnyVar>::new() };
    ($($v:expr),+ $(,)?) => {{
        let mut out = ::std::vec::Vec::new();
        $( $crate::handles::Vars::extend_into($v, &mut out); )*
        out
    }};
}
