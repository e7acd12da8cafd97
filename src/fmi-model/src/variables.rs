//! Declaration of a model's variables: the one source of truth from which the
//! modelDescription.xml, the value storage and the argument checks of every
//! `fmi2Get*`/`fmi2Set*` call are derived.

/// Causality of a scalar variable (FMI 2.0, 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
    Independent,
}

/// Variability of a scalar variable (FMI 2.0, 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// The `initial` attribute (FMI 2.0, 2.2.7).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// Which `fmi2Get*`/`fmi2Set*` family, and which value store, a variable uses.
/// Enumerations travel through `fmi2GetInteger`/`fmi2SetInteger`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Store {
    Real,
    Integer,
    Boolean,
}

/// The type element of a scalar variable.
#[derive(Clone, Debug, PartialEq)]
pub enum VarType {
    Real {
        unit: Option<&'static str>,
        display_unit: Option<&'static str>,
        min: Option<f64>,
        max: Option<f64>,
    },
    Integer,
    Boolean,
    /// Refers by name to an [`EnumerationType`] of the model definition.
    Enumeration(&'static str),
}

impl VarType {
    /// The declared range of a Real (infinite where not declared, and for the others).
    pub fn bounds(&self) -> (f64, f64) {
        match self {
            VarType::Real { min, max, .. } => (
                min.unwrap_or(f64::NEG_INFINITY),
                max.unwrap_or(f64::INFINITY),
            ),
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        }
    }
    pub fn store(&self) -> Store {
        match self {
            VarType::Real { .. } => Store::Real,
            VarType::Integer | VarType::Enumeration(_) => Store::Integer,
            VarType::Boolean => Store::Boolean,
        }
    }
}

/// A start value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Start {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// One scalar variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub value_reference: u32,
    pub description: String,
    pub ty: VarType,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<Start>,
    /// For outputs: the names of the inputs and parameters the output depends on
    /// directly, the one source of the ModelStructure `dependencies` (the inputs for
    /// `Outputs`, inputs and parameters for `InitialUnknowns`) and of which outputs a
    /// set makes stale; `None` declares "depends on all".
    pub dependencies: Option<Vec<String>>,
    /// For outputs: the output group it is computed in (see [`crate::Model::calculate_outputs`]).
    /// Groups are numbered 0, 1, ... without gaps; a read computes only the stale
    /// groups of the variables read.
    pub group: u8,
}

impl Variable {
    pub(crate) fn new(name: impl Into<String>, value_reference: u32, ty: VarType) -> Self {
        Variable {
            name: name.into(),
            value_reference,
            description: String::new(),
            ty,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            start: None,
            dependencies: None,
            group: 0,
        }
    }

    pub fn real(name: impl Into<String>, value_reference: u32) -> Self {
        Self::new(
            name,
            value_reference,
            VarType::Real {
                unit: None,
                display_unit: None,
                min: None,
                max: None,
            },
        )
    }
    pub fn integer(name: impl Into<String>, value_reference: u32) -> Self {
        Self::new(name, value_reference, VarType::Integer).variability(Variability::Discrete)
    }
    pub fn boolean(name: impl Into<String>, value_reference: u32) -> Self {
        Self::new(name, value_reference, VarType::Boolean).variability(Variability::Discrete)
    }
    pub fn enumeration(
        name: impl Into<String>,
        value_reference: u32,
        type_name: &'static str,
    ) -> Self {
        Self::new(name, value_reference, VarType::Enumeration(type_name))
            .variability(Variability::Discrete)
    }

    /// An input with its required start value.
    pub fn input(mut self, start: Start) -> Self {
        self.causality = Causality::Input;
        self.start = Some(start);
        self
    }
    /// A parameter (fixed unless [`Variable::variability`] says tunable), with its start value.
    pub fn parameter(mut self, start: Start) -> Self {
        self.causality = Causality::Parameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Exact);
        self.start = Some(start);
        self
    }
    /// An output computed by the model, depending directly on the named inputs and
    /// parameters (its value at the current time changes when one of them is set).
    pub fn output<S: Into<String>>(mut self, depends_on: impl IntoIterator<Item = S>) -> Self {
        self.causality = Causality::Output;
        self.initial = Some(Initial::Calculated);
        self.dependencies = Some(depends_on.into_iter().map(Into::into).collect());
        self
    }
    /// The output group the output is computed in (0 unless set).
    pub fn in_group(mut self, group: u8) -> Self {
        self.group = group;
        self
    }
    /// A tunable parameter: settable between steps, effective from the current
    /// communication point on ([`crate::Model::tune`] applies and validates it).
    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }
    pub fn variability(mut self, variability: Variability) -> Self {
        self.variability = variability;
        self
    }
    pub fn describe(mut self, description: impl Into<String>) -> Self {
        self.description = description.into();
        self
    }
    pub fn unit(mut self, unit: &'static str) -> Self {
        if let VarType::Real { unit: u, .. } = &mut self.ty {
            *u = Some(unit);
        }
        self
    }
    pub fn display_unit(mut self, display: &'static str) -> Self {
        if let VarType::Real { display_unit, .. } = &mut self.ty {
            *display_unit = Some(display);
        }
        self
    }
    /// Declared bounds: values outside them are refused by `fmi2SetReal`, never clamped.
    pub fn range(mut self, lo: Option<f64>, hi: Option<f64>) -> Self {
        if let VarType::Real { min, max, .. } = &mut self.ty {
            *min = lo;
            *max = hi;
        }
        self
    }
    pub fn store(&self) -> Store {
        self.ty.store()
    }
    /// Whether the variable may be set in the "instantiated" and "initialization mode" states.
    pub fn settable_before_init(&self) -> bool {
        self.variability != Variability::Constant
            && (self.causality == Causality::Input
                || matches!(self.initial, Some(Initial::Exact) | Some(Initial::Approx)))
    }
    /// Whether the variable may be set after initialization (step complete).
    pub fn settable_after_init(&self) -> bool {
        self.causality == Causality::Input
            || (self.causality == Causality::Parameter && self.variability == Variability::Tunable)
    }
    /// Whether it is a parameter that may change after initialization.
    pub fn is_tunable_parameter(&self) -> bool {
        self.causality == Causality::Parameter && self.variability == Variability::Tunable
    }
    /// Whether it is a known of the initialization (FMI 2.0, 2.2.8): an input or a
    /// variable with initial exact, on which an InitialUnknown may depend.
    pub fn is_known_at_initialization(&self) -> bool {
        self.causality == Causality::Input || self.initial == Some(Initial::Exact)
    }
    /// Whether reading it needs the model's outputs to be up to date.
    pub fn is_computed(&self) -> bool {
        matches!(
            self.causality,
            Causality::Output | Causality::Local | Causality::CalculatedParameter
        )
    }
}

/// A unit and its SI base-unit exponents (only those we use).
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub kg: i32,
    pub m: i32,
    pub s: i32,
    pub rad: i32,
    /// Display units: name and factor (display = factor * value).
    pub display: Vec<(&'static str, f64)>,
}

impl Unit {
    /// The unit `name` of these exponents of the base units kg, m, s and rad, without
    /// display units.
    pub fn new(name: &'static str, [kg, m, s, rad]: [i32; 4]) -> Self {
        Unit {
            name,
            kg,
            m,
            s,
            rad,
            display: Vec::new(),
        }
    }
}

/// An enumeration type: items get the values 1, 2, ... in declaration order.
#[derive(Clone, Debug, PartialEq)]
pub struct EnumerationType {
    pub name: &'static str,
    pub description: &'static str,
    pub items: Vec<(&'static str, &'static str)>,
}

impl EnumerationType {
    /// The FMI value of the named item.
    pub fn value_of(&self, item: &str) -> Option<i32> {
        self.items
            .iter()
            .position(|(name, _)| *name == item)
            .map(|i| i as i32 + 1)
    }
    pub fn contains(&self, value: i32) -> bool {
        value >= 1 && (value as usize) <= self.items.len()
    }
}

/// The values of all variables of one instance, indexed by value reference.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Values {
    pub reals: Vec<f64>,
    pub integers: Vec<i32>,
    pub booleans: Vec<bool>,
}

impl Values {
    #[inline]
    pub fn real(&self, vr: u32) -> f64 {
        self.reals[vr as usize]
    }
    #[inline]
    pub fn integer(&self, vr: u32) -> i32 {
        self.integers[vr as usize]
    }
    #[inline]
    pub fn boolean(&self, vr: u32) -> bool {
        self.booleans[vr as usize]
    }
    #[inline]
    pub fn set_real(&mut self, vr: u32, value: f64) {
        self.reals[vr as usize] = value;
    }
    #[inline]
    pub fn set_boolean(&mut self, vr: u32, value: bool) {
        self.booleans[vr as usize] = value;
    }
    /// Three consecutive reals starting at `vr` (the per-joint vectors).
    #[inline]
    pub fn real3(&self, vr: [u32; 3]) -> [f64; 3] {
        [self.real(vr[0]), self.real(vr[1]), self.real(vr[2])]
    }
    #[inline]
    pub fn set_real3(&mut self, vr: [u32; 3], value: [f64; 3]) {
        for (r, v) in vr.iter().zip(value) {
            self.set_real(*r, v);
        }
    }
}
