//! The validated, indexed model description shared by all instances of a model,
//! whatever the FMI version: the definition checked once, what every get and set
//! checks of each value reference, the start values, the output groups and the Model
//! Exchange states. Each version adds its own document and identity (the FMI 2.0
//! description its XML and GUID, the FMI 3.0 one its arrays, XML and token).

use fmi_model::variables::{
    Causality, EnumerationType, Initial, Start, Store, Values, VarType, Variability, Variable,
};
use fmi_model::ModelDefinition;
use std::sync::atomic::{AtomicUsize, Ordering};

/// What every get and set checks of one (FMI 2.0, scalar) value reference, derived once from
/// its [`Variable`] when the description is built (instead of from causality,
/// variability and initial at every call).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Access {
    /// Index into `definition.variables`; [`Access::NONE`] for an unused value reference.
    pub variable: u32,
    /// [`Variable::is_computed`]: reading it needs the outputs to be current.
    pub computed: bool,
    /// [`Variable::settable_before_init`].
    pub settable_before_init: bool,
    /// [`Variable::settable_after_init`].
    pub settable_after_init: bool,
    /// [`Variable::is_tunable_parameter`]: a set after initialization goes through
    /// [`fmi_model::Model::tune`].
    pub tunable: bool,
    /// For a computed variable: the output groups a read of it needs current (its
    /// own group; every group for a computed variable that is not an output).
    pub needs: u64,
    /// For a known (input, parameter): the output groups that depend on it directly,
    /// made stale when it is set.
    pub invalidates: u64,
    /// The declared range of a Real (infinite when not declared).
    pub min: f64,
    pub max: f64,
}

impl Access {
    pub const NONE: u32 = u32::MAX;
    const UNUSED: Access = Access {
        variable: Access::NONE,
        computed: false,
        settable_before_init: false,
        settable_after_init: false,
        tunable: false,
        needs: 0,
        invalidates: 0,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
    };
    fn of(index: usize, v: &Variable, def: &ModelDefinition, all_groups: u64) -> Access {
        let (min, max) = v.ty.bounds();
        let needs = match v.causality {
            Causality::Output => 1u64 << v.group,
            _ if v.is_computed() => all_groups,
            _ => 0,
        };
        // The groups with an output that depends on v (or on everything).
        let invalidates = if v.is_computed() {
            0
        } else {
            def.variables
                .iter()
                .filter(|o| o.causality == Causality::Output)
                .filter(|o| {
                    o.dependencies
                        .as_ref()
                        .is_none_or(|deps| deps.contains(&v.name))
                })
                .fold(0, |mask, o| mask | 1u64 << o.group)
        };
        Access {
            variable: u32::try_from(index).expect("fewer than 2^32 variables"),
            computed: v.is_computed(),
            settable_before_init: v.settable_before_init(),
            settable_after_init: v.settable_after_init(),
            tunable: v.is_tunable_parameter(),
            needs,
            invalidates,
            min,
            max,
        }
    }
}

/// A model definition checked for consistency, with lookup tables and its GUID.
#[derive(Debug)]
pub struct Description {
    pub definition: ModelDefinition,
    /// Per store, value reference -> what a get or set checks of it.
    real_access: Vec<Access>,
    integer_access: Vec<Access>,
    boolean_access: Vec<Access>,
    /// Values at the start values of the definition.
    pub start_values: Values,
    /// One bit per output group (bit g for group g).
    pub all_groups: u64,
    /// Declared when the FMU implements Model Exchange too (the same archive and binary).
    pub model_exchange: Option<ModelExchange>,
    /// Live instances and FMU states made through the C ABI, which point into this
    /// description: it is not freed while any is alive ([`crate::cache`]).
    users: AtomicUsize,
}

impl Description {
    /// Checks the definition (unique names and value references, legal
    /// causality/variability/initial combinations, start values where required,
    /// units and types defined, dependencies naming inputs) and indexes it.
    pub fn new(definition: ModelDefinition) -> Result<Self, String> {
        Self::build(definition, None)
    }

    /// [`Description::new`] for a model also exported for Model Exchange, with its
    /// continuous states as (state, derivative) names in state-vector order
    /// ([`fmi_model::ContinuousModel::continuous_states`]).
    pub fn with_model_exchange(
        definition: ModelDefinition,
        states: Vec<(String, String)>,
    ) -> Result<Self, String> {
        Self::build(definition, Some(states))
    }

    fn build(
        definition: ModelDefinition,
        states: Option<Vec<(String, String)>>,
    ) -> Result<Self, String> {
        check(&definition)?;
        let groups = group_count(&definition);
        let all_groups = if groups == 64 {
            u64::MAX
        } else {
            (1u64 << groups) - 1
        };
        let mut access = [Vec::new(), Vec::new(), Vec::new()];
        for (i, v) in definition.variables.iter().enumerate() {
            let table = &mut access[store_slot(v.store())];
            let vr = v.value_reference as usize;
            if table.len() <= vr {
                table.resize(vr + 1, Access::UNUSED);
            }
            table[vr] = Access::of(i, v, &definition, all_groups);
        }
        let [real_access, integer_access, boolean_access] = access;
        let mut start_values = Values {
            reals: vec![0.0; real_access.len()],
            integers: vec![0; integer_access.len()],
            booleans: vec![false; boolean_access.len()],
        };
        for v in &definition.variables {
            let vr = v.value_reference as usize;
            match v.start {
                Some(Start::Real(x)) => start_values.reals[vr] = x,
                Some(Start::Integer(x)) => start_values.integers[vr] = x,
                Some(Start::Boolean(x)) => start_values.booleans[vr] = x,
                None => {}
            }
        }
        let model_exchange = states
            .map(|s| ModelExchange::resolve(&definition, &s, all_groups))
            .transpose()?;
        Ok(Description {
            definition,
            real_access,
            integer_access,
            boolean_access,
            start_values,
            all_groups,
            model_exchange,
            users: AtomicUsize::new(0),
        })
    }

    /// The number of output groups.
    pub fn group_count(&self) -> usize {
        self.all_groups.count_ones() as usize
    }

    /// An instance or FMU state now refers to this description.
    pub fn add_user(&self) {
        self.users.fetch_add(1, Ordering::AcqRel);
    }

    /// An instance or FMU state that referred to this description is gone.
    pub fn remove_user(&self) {
        self.users.fetch_sub(1, Ordering::AcqRel);
    }

    /// How many instances and FMU states refer to this description.
    pub fn users(&self) -> usize {
        self.users.load(Ordering::Acquire)
    }

    /// What a get or set checks of this value reference in this store; `None` when
    /// no variable has it.
    #[inline]
    pub fn access(&self, store: Store, vr: u32) -> Option<&Access> {
        let table = match store {
            Store::Real => &self.real_access,
            Store::Integer => &self.integer_access,
            Store::Boolean => &self.boolean_access,
        };
        table
            .get(vr as usize)
            .filter(|a| a.variable != Access::NONE)
    }

    /// The variable with this value reference in this store.
    #[inline]
    pub fn variable(&self, store: Store, vr: u32) -> Option<&Variable> {
        self.access(store, vr)
            .map(|a| &self.definition.variables[a.variable as usize])
    }

    pub fn by_name(&self, name: &str) -> Option<&Variable> {
        self.definition.variables.iter().find(|v| v.name == name)
    }

    pub fn enumeration(&self, name: &str) -> Option<&EnumerationType> {
        self.definition.enumerations.iter().find(|e| e.name == name)
    }

    /// The variables with causality output, in document order.
    pub fn outputs(&self) -> impl Iterator<Item = (usize, &Variable)> {
        self.definition
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
    }
}

/// Output groups are numbered 0..n; a model without outputs has one (empty) group.
fn group_count(def: &ModelDefinition) -> usize {
    def.variables
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .map(|v| v.group as usize + 1)
        .max()
        .unwrap_or(1)
}

fn store_slot(store: Store) -> usize {
    match store {
        Store::Real => 0,
        Store::Integer => 1,
        Store::Boolean => 2,
    }
}

fn check(def: &ModelDefinition) -> Result<(), String> {
    use fmi_model::variables::Variability as V;
    use Causality as C;
    let mut names = std::collections::HashSet::new();
    let mut refs = std::collections::HashSet::new();
    for v in &def.variables {
        let who = &v.name;
        if !names.insert(v.name.as_str()) {
            return Err(format!("variable name {who} is declared twice"));
        }
        if !refs.insert((store_slot(v.store()), v.value_reference)) {
            return Err(format!(
                "value reference {} of {who} is used twice for one type",
                v.value_reference
            ));
        }
        if v.description.is_empty() {
            return Err(format!("variable {who} has no description"));
        }
        // FMI 2.0 section 2.2.7: the legal combinations we use.
        let legal = match (v.causality, v.variability) {
            (C::Parameter, V::Fixed | V::Tunable) => v.initial == Some(Initial::Exact),
            (C::CalculatedParameter, V::Fixed | V::Tunable) => {
                matches!(v.initial, Some(Initial::Calculated) | Some(Initial::Approx))
            }
            (C::Input, V::Discrete | V::Continuous) => v.initial.is_none(),
            (C::Output | C::Local, V::Discrete | V::Continuous) => v.initial.is_some(),
            (C::Independent, V::Continuous) => v.initial.is_none(),
            _ => false,
        };
        if !legal {
            return Err(format!(
                "variable {who}: causality {:?} with variability {:?} and initial {:?} is not legal",
                v.causality, v.variability, v.initial
            ));
        }
        if !matches!(v.ty, VarType::Real { .. }) && v.variability == V::Continuous {
            return Err(format!("variable {who}: only Reals may be continuous"));
        }
        let needs_start = v.causality == C::Input
            || matches!(v.initial, Some(Initial::Exact) | Some(Initial::Approx));
        let forbids_start = v.initial == Some(Initial::Calculated) || v.causality == C::Independent;
        if needs_start && v.start.is_none() {
            return Err(format!("variable {who} needs a start value"));
        }
        if forbids_start && v.start.is_some() {
            return Err(format!("variable {who} must not have a start value"));
        }
        let start_fits = match (&v.ty, v.start) {
            (_, None) => true,
            (VarType::Real { min, max, .. }, Some(Start::Real(x))) => {
                x.is_finite() && min.is_none_or(|m| x >= m) && max.is_none_or(|m| x <= m)
            }
            (VarType::Integer, Some(Start::Integer(_))) => true,
            (VarType::Boolean, Some(Start::Boolean(_))) => true,
            (VarType::Enumeration(t), Some(Start::Integer(x))) => def
                .enumerations
                .iter()
                .find(|e| e.name == *t)
                .is_some_and(|e| e.contains(x)),
            _ => false,
        };
        if !start_fits {
            return Err(format!("variable {who}: start value does not fit its type"));
        }
        match &v.ty {
            VarType::Real {
                unit, display_unit, ..
            } => {
                if let Some(u) = unit {
                    let Some(def_unit) = def.units.iter().find(|x| x.name == *u) else {
                        return Err(format!("variable {who}: unit {u} is not defined"));
                    };
                    if let Some(d) = display_unit {
                        if !def_unit.display.iter().any(|(n, _)| n == d) {
                            return Err(format!("variable {who}: display unit {d} is not defined"));
                        }
                    }
                } else if display_unit.is_some() {
                    return Err(format!("variable {who}: display unit without unit"));
                }
            }
            VarType::Enumeration(t) if !def.enumerations.iter().any(|e| e.name == *t) => {
                return Err(format!(
                    "variable {who}: enumeration type {t} is not defined"
                ));
            }
            _ => {}
        }
        match (&v.dependencies, v.causality) {
            (Some(deps), C::Output) => {
                for (k, d) in deps.iter().enumerate() {
                    let known = def
                        .variables
                        .iter()
                        .any(|x| &x.name == d && x.is_known_at_initialization());
                    if !known {
                        return Err(format!(
                            "output {who} depends on {d}, which is neither an input nor a parameter"
                        ));
                    }
                    if deps[..k].contains(d) {
                        return Err(format!("output {who} names the dependency {d} twice"));
                    }
                }
            }
            (Some(_), _) => {
                return Err(format!("variable {who}: only outputs declare dependencies"))
            }
            _ => {}
        }
        if v.group != 0 && v.causality != C::Output {
            return Err(format!(
                "variable {who}: only outputs belong to output groups"
            ));
        }
        if v.group >= 64 {
            return Err(format!(
                "variable {who}: output group {} (at most 64 groups)",
                v.group
            ));
        }
    }
    let groups = group_count(def);
    for g in 0..groups {
        let used = def
            .variables
            .iter()
            .any(|v| v.causality == C::Output && v.group as usize == g);
        if !used && def.variables.iter().any(|v| v.causality == C::Output) {
            return Err(format!(
                "output group {g} has no output (groups are 0, 1, ... without gaps)"
            ));
        }
    }
    Ok(())
}

/// What a model description declares for Model Exchange: the continuous states and
/// their derivatives as Real value references, in state-vector order
/// ([`fmi_model::ContinuousModel::continuous_states`]), resolved and checked once.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelExchange {
    pub states: Vec<u32>,
    pub derivatives: Vec<u32>,
    /// The output groups a read of the derivatives needs current.
    pub derivative_needs: u64,
}

impl ModelExchange {
    /// Resolves the (state, derivative) names against the definition: both continuous
    /// Reals the model computes, each state and each derivative named once.
    pub fn resolve(
        def: &ModelDefinition,
        states: &[(String, String)],
        all_groups: u64,
    ) -> Result<Self, String> {
        let real = |name: &str| -> Result<&Variable, String> {
            let v = def
                .variables
                .iter()
                .find(|v| v.name == name)
                .ok_or_else(|| {
                    format!("continuous state or derivative {name} is not a variable")
                })?;
            if !matches!(v.ty, VarType::Real { .. })
                || v.variability != Variability::Continuous
                || !v.is_computed()
            {
                return Err(format!(
                    "{name}: continuous states and derivatives are continuous Reals the model computes"
                ));
            }
            Ok(v)
        };
        let mut me = ModelExchange {
            states: Vec::with_capacity(states.len()),
            derivatives: Vec::with_capacity(states.len()),
            derivative_needs: 0,
        };
        for (state, derivative) in states {
            let (s, d) = (real(state)?, real(derivative)?);
            if me.states.contains(&s.value_reference) {
                return Err(format!("{state} is listed as a continuous state twice"));
            }
            if me.derivatives.contains(&d.value_reference) {
                return Err(format!("{derivative} is the derivative of two states"));
            }
            me.states.push(s.value_reference);
            me.derivatives.push(d.value_reference);
            me.derivative_needs |= match d.causality {
                Causality::Output => 1u64 << d.group,
                _ => all_groups,
            };
        }
        Ok(me)
    }

    /// The state whose derivative the Real with value reference `vr` is, if any.
    pub fn state_of_derivative(&self, vr: u32) -> Option<u32> {
        self.derivatives
            .iter()
            .position(|&d| d == vr)
            .map(|k| self.states[k])
    }
}
