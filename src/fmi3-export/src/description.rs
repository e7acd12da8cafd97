//! The FMI 3.0 view of a model definition: the FMI 2.0 scalars grouped into arrays,
//! new value references, and what every get and set checks of them.

use fmi_export::Description;
use fmi_model::{Causality, Initial, ModelDefinition, Start, Store, VarType, Variable};
use std::collections::HashMap;

/// The FMI 3.0 type of a variable (its element in ModelVariables and its get/set family).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fmi3Type {
    /// fmi3GetFloat64/fmi3SetFloat64.
    Float64,
    /// fmi3GetInt32/fmi3SetInt32 (an FMI 2.0 Integer).
    Int32,
    /// fmi3GetBoolean/fmi3SetBoolean.
    Boolean,
    /// An enumeration of the named type: fmi3GetInt64/fmi3SetInt64 (FMI 3.0, 2.4.7.4).
    Enumeration(&'static str),
}

/// One FMI 3.0 variable: a scalar, or an array of the FMI 2.0 scalars `name[1..n]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Fmi3Variable {
    pub name: String,
    pub value_reference: u32,
    pub description: String,
    pub ty: Fmi3Type,
    /// The FMI 2.0 value references (in the store of `ty`) of the elements, in order.
    pub elements: Vec<u32>,
    /// Indices into the definition's variables of the elements (the first one carries
    /// causality, variability, unit and range, which all elements share).
    pub sources: Vec<usize>,
    /// `Some(n)` for an array of n elements.
    pub dimension: Option<usize>,
    /// FMI 3.0 value references of the inputs an output depends on (`None`: all).
    pub dependencies: Option<Vec<u32>>,
    /// Checks of every get and set, as for the FMI 2.0 elements.
    pub computed: bool,
    pub settable_before_init: bool,
    pub settable_after_init: bool,
    pub min: f64,
    pub max: f64,
    /// Model Exchange: the value reference of the state this variable is the derivative of.
    pub derivative_of: Option<u32>,
}

impl Fmi3Variable {
    pub fn store(&self) -> Store {
        match self.ty {
            Fmi3Type::Float64 => Store::Real,
            Fmi3Type::Int32 | Fmi3Type::Enumeration(_) => Store::Integer,
            Fmi3Type::Boolean => Store::Boolean,
        }
    }
    /// Number of values a get or set of this variable moves.
    pub fn len(&self) -> usize {
        self.elements.len()
    }
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }
}

/// What the hot get and set calls check of one FMI 3.0 value reference, derived once
/// from its [`Fmi3Variable`]: one small entry per value reference, the elements a
/// contiguous run of [`Fmi3Description::flat_elements`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Access3 {
    /// `None`: no variable has this value reference.
    pub ty: Option<Fmi3Type>,
    /// The independent variable `time`.
    pub time: bool,
    pub computed: bool,
    pub settable_before_init: bool,
    pub settable_after_init: bool,
    /// An input (the only variables set in Continuous-Time Mode).
    pub input: bool,
    /// A tunable parameter: a set in Step Mode or Event Mode goes through
    /// [`fmi_model::Model::tune`].
    pub tunable: bool,
    /// The output groups a read needs current, and those a set makes stale: the
    /// union over the elements of the FMI 2.0 layer's
    /// [`fmi_export::description::Access`].
    pub needs: u64,
    pub invalidates: u64,
    pub first: u32,
    pub len: u32,
    pub min: f64,
    pub max: f64,
}

impl Access3 {
    const UNUSED: Access3 = Access3 {
        ty: None,
        time: false,
        computed: false,
        settable_before_init: false,
        settable_after_init: false,
        input: false,
        tunable: false,
        needs: 0,
        invalidates: 0,
        first: 0,
        len: 0,
        min: f64::NEG_INFINITY,
        max: f64::INFINITY,
    };
}

/// The value reference of the independent variable `time` (get only).
pub const TIME_VALUE_REFERENCE: u32 = 0;

/// What Model Exchange adds: the continuous states and their derivatives.
#[derive(Clone, Debug, PartialEq)]
pub struct ModelExchange {
    /// FMI 2.0 (Real) value references of the state vector's elements, in order.
    pub state_elements: Vec<u32>,
    /// Those of their derivatives, in the same order.
    pub derivative_elements: Vec<u32>,
    /// (state, derivative) FMI 3.0 value references, in the order of the state vector.
    pub pairs: Vec<(u32, u32)>,
    /// The output groups the derivatives are computed in.
    pub derivative_needs: u64,
}

/// A checked FMI 2.0 description with its FMI 3.0 variables, XML and token.
#[derive(Debug)]
pub struct Fmi3Description {
    /// The model's own description: its checks, start values and enumerations.
    pub base: Description,
    pub variables: Vec<Fmi3Variable>,
    /// FMI 3.0 value reference -> index into `variables` (`None`: unused or `time`).
    by_value_reference: Vec<Option<u32>>,
    /// Per value reference, what a get or set checks ([`Access3`]).
    access: Vec<Access3>,
    /// The FMI 2.0 value references of all elements, variable after variable.
    pub flat_elements: Vec<u32>,
    /// The modelDescription.xml without `generationDateAndTime`.
    pub xml: String,
    pub instantiation_token: String,
    /// Declared when the model is also exported for Model Exchange.
    pub model_exchange: Option<ModelExchange>,
}

/// Splits `a[k]b` into (`a`, k, `b`); `None` for a name without one index.
fn split_index(name: &str) -> Option<(&str, usize, &str)> {
    let open = name.find('[')?;
    let close = open + name[open..].find(']')?;
    let k: usize = name[open + 1..close].parse().ok()?;
    let (prefix, suffix) = (&name[..open], &name[close + 1..]);
    if suffix.contains('[') || k == 0 {
        return None;
    }
    Some((prefix, k, suffix))
}

/// The name of the array of the elements `a[k]b`: `a` + `b` (`q[2]` -> `q`,
/// `fault[2].kind` -> `fault.kind`).
fn array_name(prefix: &str, suffix: &str) -> String {
    format!("{prefix}{suffix}")
}

/// Replaces the number `k` standing alone (not part of a longer number or word) by `i`.
fn index_to_i(text: &str, k: usize) -> String {
    let digits = k.to_string();
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < text.len() {
        let rest = &text[i..];
        let before_ok = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'.');
        let after = i + digits.len();
        let after_ok = after >= text.len()
            || !(bytes[after].is_ascii_alphanumeric()
                || (bytes[after] == b'.'
                    && bytes.get(after + 1).is_some_and(|b| b.is_ascii_digit())));
        if before_ok && rest.starts_with(&digits) && after_ok {
            out.push('i');
            i = after;
        } else {
            let c = rest.chars().next().expect("not at the end");
            out.push(c);
            i += c.len_utf8();
        }
    }
    out
}

/// One description for an array: the elements' own when they differ only in their
/// index (`angle of joint 1`, `angle of joint 2` -> `angle of joint i`), else all of them.
fn array_description(descriptions: &[&str]) -> String {
    let general: Vec<String> = descriptions
        .iter()
        .enumerate()
        .map(|(i, d)| index_to_i(d, i + 1))
        .collect();
    if general.iter().all(|g| g == &general[0]) && general[0] != descriptions[0] {
        format!("element i: {}", general[0])
    } else if descriptions.iter().all(|d| *d == descriptions[0]) {
        descriptions[0].to_string()
    } else {
        descriptions
            .iter()
            .enumerate()
            .map(|(i, d)| format!("[{}] {d}", i + 1))
            .collect::<Vec<_>>()
            .join("; ")
    }
}

fn fmi3_type(v: &Variable) -> Fmi3Type {
    match v.ty {
        VarType::Real { .. } => Fmi3Type::Float64,
        VarType::Integer => Fmi3Type::Int32,
        VarType::Boolean => Fmi3Type::Boolean,
        VarType::Enumeration(t) => Fmi3Type::Enumeration(t),
    }
}

impl fmi_export::cache::CountsUsers for Fmi3Description {
    /// The instances and FMU states are counted in the FMI 2.0 description inside.
    fn users(&self) -> usize {
        self.base.users()
    }
}

impl Fmi3Description {
    /// The description without its document (`xml` and `instantiation_token` empty):
    /// [`Fmi3Description::new`] (in [`crate::xml`], which writes them) completes it.
    pub(crate) fn build(
        definition: ModelDefinition,
        states: Option<Vec<(String, String)>>,
    ) -> Result<Self, String> {
        let base = Description::new(definition)?;
        let def = &base.definition;
        // Groups in the order of their first element.
        let mut order: Vec<String> = Vec::new();
        let mut groups: HashMap<String, Vec<(usize, usize)>> = HashMap::new();
        for (i, v) in def.variables.iter().enumerate() {
            let (key, k) = match split_index(&v.name) {
                Some((prefix, k, suffix)) => (array_name(prefix, suffix), k),
                None => (v.name.clone(), 0),
            };
            let members = groups.entry(key.clone()).or_default();
            if members.is_empty() {
                order.push(key);
            }
            members.push((k, i));
        }
        // Which FMI 3.0 variable each FMI 2.0 name belongs to (for dependencies).
        let mut owner: HashMap<&str, u32> = HashMap::new();
        for (n, key) in order.iter().enumerate() {
            for &(_, i) in &groups[key] {
                owner.insert(def.variables[i].name.as_str(), n as u32 + 1);
            }
        }
        let mut variables = Vec::with_capacity(order.len());
        for (n, key) in order.iter().enumerate() {
            let mut members = groups[key].clone();
            members.sort_by_key(|&(k, _)| k);
            let scalar = members.len() == 1 && members[0].0 == 0;
            if !scalar {
                for (expected, &(k, i)) in members.iter().enumerate() {
                    if k != expected + 1 {
                        return Err(format!(
                            "{}: the elements of the array {key} must be numbered 1..{} once each",
                            def.variables[i].name,
                            members.len()
                        ));
                    }
                }
            }
            let first = &def.variables[members[0].1];
            let deps_of = |v: &Variable| {
                v.dependencies.as_ref().map(|d| {
                    let mut out: Vec<u32> = Vec::new();
                    for name in d {
                        let vr = owner[name.as_str()];
                        if !out.contains(&vr) {
                            out.push(vr);
                        }
                    }
                    out
                })
            };
            for &(_, i) in &members[1..] {
                let v = &def.variables[i];
                let same = v.ty == first.ty
                    && v.causality == first.causality
                    && v.variability == first.variability
                    && v.initial == first.initial
                    && v.start.is_some() == first.start.is_some();
                if !same {
                    return Err(format!(
                        "{} differs from {} in more than its start value, description and dependencies; they cannot form the FMI 3.0 array {key}",
                        v.name, first.name
                    ));
                }
            }
            let descriptions: Vec<&str> = members
                .iter()
                .map(|&(_, i)| def.variables[i].description.as_str())
                .collect();
            let (min, max) = first.ty.bounds();
            variables.push(Fmi3Variable {
                name: key.clone(),
                value_reference: n as u32 + 1,
                description: if scalar {
                    first.description.clone()
                } else {
                    array_description(&descriptions)
                },
                ty: fmi3_type(first),
                elements: members
                    .iter()
                    .map(|&(_, i)| def.variables[i].value_reference)
                    .collect(),
                sources: members.iter().map(|&(_, i)| i).collect(),
                dimension: (!scalar).then_some(members.len()),
                // Declared per array (providesPerElementDependencies="false"): the
                // union of the elements' (tau_actual[2] depends on tau[2] only, the
                // array tau_actual on the array tau); undeclared if one element is.
                dependencies: members.iter().try_fold(Vec::new(), |mut all, &(_, i)| {
                    let deps = deps_of(&def.variables[i])?;
                    for vr in deps {
                        if !all.contains(&vr) {
                            all.push(vr);
                        }
                    }
                    Some(all)
                }),
                computed: first.is_computed(),
                settable_before_init: first.settable_before_init(),
                settable_after_init: first.settable_after_init(),
                min,
                max,
                derivative_of: None,
            });
        }
        if variables.iter().any(|v| v.name == "time") {
            return Err("the name time is the FMI 3.0 independent variable's".into());
        }
        let mut by_value_reference = vec![None; variables.len() + 1];
        let mut access = vec![Access3::UNUSED; variables.len() + 1];
        access[TIME_VALUE_REFERENCE as usize] = Access3 {
            ty: Some(Fmi3Type::Float64),
            time: true,
            len: 1,
            ..Access3::UNUSED
        };
        let mut flat_elements = Vec::new();
        for (i, v) in variables.iter().enumerate() {
            by_value_reference[v.value_reference as usize] = Some(i as u32);
            let (mut needs, mut invalidates, mut tunable) = (0, 0, false);
            for &e in &v.elements {
                let a = base
                    .access(v.store(), e)
                    .expect("an element of the definition");
                needs |= a.needs;
                invalidates |= a.invalidates;
                tunable |= a.tunable;
            }
            access[v.value_reference as usize] = Access3 {
                ty: Some(v.ty),
                time: false,
                computed: v.computed,
                settable_before_init: v.settable_before_init,
                settable_after_init: v.settable_after_init,
                input: base.definition.variables[v.sources[0]].causality == Causality::Input,
                tunable,
                needs,
                invalidates,
                first: flat_elements.len() as u32,
                len: v.len() as u32,
                min: v.min,
                max: v.max,
            };
            flat_elements.extend_from_slice(&v.elements);
        }
        let model_exchange = match states {
            Some(states) => Some(model_exchange(&base, &mut variables, &states)?),
            None => None,
        };
        let d = Fmi3Description {
            base,
            variables,
            by_value_reference,
            access,
            flat_elements,
            xml: String::new(),
            instantiation_token: String::new(),
            model_exchange,
        };
        Ok(d)
    }

    pub fn definition(&self) -> &ModelDefinition {
        &self.base.definition
    }

    /// The variable with this FMI 3.0 value reference (`time` has none here).
    #[inline]
    pub fn variable(&self, vr: u32) -> Option<&Fmi3Variable> {
        match self.by_value_reference.get(vr as usize) {
            Some(Some(i)) => Some(&self.variables[*i as usize]),
            _ => None,
        }
    }

    /// What a get or set checks of `vr` (an unused entry for an unknown one).
    #[inline]
    pub fn access(&self, vr: u32) -> &Access3 {
        self.access.get(vr as usize).unwrap_or(&Access3::UNUSED)
    }

    /// The FMI 2.0 value references of the elements behind an access entry.
    #[inline]
    pub fn elements_of(&self, a: &Access3) -> &[u32] {
        &self.flat_elements[a.first as usize..(a.first + a.len) as usize]
    }

    pub fn by_name(&self, name: &str) -> Option<&Fmi3Variable> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The FMI 2.0 element behind a variable (its first).
    pub fn source(&self, v: &Fmi3Variable) -> &Variable {
        &self.base.definition.variables[v.sources[0]]
    }

    /// The start values of a variable, one per element.
    pub fn starts(&self, v: &Fmi3Variable) -> Vec<Start> {
        v.sources
            .iter()
            .filter_map(|&i| self.base.definition.variables[i].start)
            .collect()
    }

    /// Outputs, and the initial unknowns of FMI 3.0, 2.4.8: outputs with initial
    /// approx or calculated, and calculated parameters.
    pub fn outputs(&self) -> impl Iterator<Item = &Fmi3Variable> {
        self.variables
            .iter()
            .filter(move |v| self.source(v).causality == Causality::Output)
    }
    pub fn initial_unknowns(&self) -> impl Iterator<Item = &Fmi3Variable> {
        self.variables.iter().filter(move |v| {
            let s = self.source(v);
            (s.causality == Causality::Output
                && matches!(s.initial, Some(Initial::Approx) | Some(Initial::Calculated)))
                || s.causality == Causality::CalculatedParameter
        })
    }
}

/// Maps the (state, derivative) element names onto the FMI 3.0 arrays, checking that
/// each state array has one derivative array, element for element, in vector order.
fn model_exchange(
    base: &Description,
    variables: &mut [Fmi3Variable],
    states: &[(String, String)],
) -> Result<ModelExchange, String> {
    let def = &base.definition;
    // FMI 2.0 name -> (index into variables, element index).
    let mut at: HashMap<&str, (usize, usize)> = HashMap::new();
    for (n, v) in variables.iter().enumerate() {
        for (e, &i) in v.sources.iter().enumerate() {
            at.insert(def.variables[i].name.as_str(), (n, e));
        }
    }
    let real = |variables: &[Fmi3Variable], name: &str| -> Result<(usize, usize), String> {
        let &(n, e) = at
            .get(name)
            .ok_or_else(|| format!("continuous state or derivative {name} is not a variable"))?;
        if variables[n].ty != Fmi3Type::Float64 || !variables[n].computed {
            return Err(format!(
                "{name}: continuous states and derivatives are Reals the model computes"
            ));
        }
        Ok((n, e))
    };
    let mut me = ModelExchange {
        state_elements: Vec::new(),
        derivative_elements: Vec::new(),
        pairs: Vec::new(),
        derivative_needs: 0,
    };
    let mut k = 0;
    while k < states.len() {
        let (sn, se) = real(variables, &states[k].0)?;
        let (dn, de) = real(variables, &states[k].1)?;
        let len = variables[sn].len();
        if se != 0 || de != 0 || variables[dn].len() != len || k + len > states.len() {
            return Err(format!(
                "the states must be whole arrays with whole arrays of derivatives, in order ({} -> {})",
                states[k].0, states[k].1
            ));
        }
        for j in 0..len {
            let (s2, e2) = real(variables, &states[k + j].0)?;
            let (d2, f2) = real(variables, &states[k + j].1)?;
            if (s2, e2, d2, f2) != (sn, j, dn, j) {
                return Err(format!(
                    "{} -> {}: element {} of the arrays {} -> {} expected here",
                    states[k + j].0,
                    states[k + j].1,
                    j + 1,
                    variables[sn].name,
                    variables[dn].name
                ));
            }
            me.state_elements.push(variables[sn].elements[j]);
            me.derivative_elements.push(variables[dn].elements[j]);
            me.derivative_needs |= base
                .access(Store::Real, variables[dn].elements[j])
                .expect("a Real of the definition")
                .needs;
        }
        if variables[dn].derivative_of.is_some() {
            return Err(format!(
                "{} is the derivative of two states",
                variables[dn].name
            ));
        }
        variables[dn].derivative_of = Some(variables[sn].value_reference);
        me.pairs
            .push((variables[sn].value_reference, variables[dn].value_reference));
        k += len;
    }
    Ok(me)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_split_into_array_and_index() {
        assert_eq!(split_index("q[2]"), Some(("q", 2, "")));
        assert_eq!(split_index("fault[3].kind"), Some(("fault", 3, ".kind")));
        assert_eq!(split_index("omega"), None);
        assert_eq!(split_index("a[0]"), None);
        assert_eq!(split_index("a[1][2]"), None);
    }

    #[test]
    fn descriptions_generalize_over_the_index() {
        assert_eq!(
            array_description(&["angle of joint 1", "angle of joint 2", "angle of joint 3"]),
            "element i: angle of joint i"
        );
        assert_eq!(
            array_description(&["|r[1]| over 1.5", "|r[2]| over 1.5"]),
            "element i: |r[i]| over 1.5"
        );
        assert_eq!(array_description(&["same", "same"]), "same");
        assert_eq!(array_description(&["a", "b"]), "[1] a; [2] b");
        // A 1 that is not the index stays.
        assert_eq!(
            index_to_i("fault 1 at t1 = 1.5 of 1", 1),
            "fault i at t1 = 1.5 of i"
        );
    }
}
