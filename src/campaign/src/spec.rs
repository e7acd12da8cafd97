//! The campaign file (TOML) and its expansion into scenarios.
//!
//! ```toml
//! name = "example"
//! duration = 20.0          # s
//! step = 1e-3              # s, or a list of steps repeated as a pattern: [1e-3, 2e-3]
//! start = "reference"      # or "rest"
//!
//! [controller]             # interface-page parameters of Aftc.fmu, for every scenario
//! filter_time = 0.01
//! [plant]                  # of Puma560.fmu
//! uncertainty = true
//!
//! [[grid]]                 # the product of its lists
//! kind = ["bias"]          # bias, gain or none
//! joint = [1, 2, 3]
//! value = [2.0, 5.0]       # N.m for bias, a fraction of the command for gain
//! time = [5.0]             # onset, s
//! rate = [20.0]            # 1/s of 1 - exp(-rate (t - time)); omitted: abrupt
//!
//! [[grid]]
//! kind = "none"
//! count = 10               # healthy runs
//! ```
//!
//! Every refusal names the key and its line.

use serde::Deserialize;
use std::collections::BTreeMap;
use std::ops::Range;
use toml::Spanned;

/// Why a campaign file was refused: each names the file and, where there is one,
/// the line and the key.
#[derive(Debug, thiserror::Error)]
pub enum SpecError {
    /// A key whose value is refused.
    #[error("{origin}: line {line}: `{key}`: {what}")]
    Key {
        origin: String,
        line: usize,
        key: String,
        what: String,
    },
    /// Not TOML, or not the campaign's tables (the parser's message).
    #[error("{origin}: {}{message}", line.map_or(String::new(), |l| format!("line {l}: ")))]
    Syntax {
        origin: String,
        line: Option<usize>,
        message: String,
    },
    /// A campaign with no scenario.
    #[error("{origin}: no [[grid]] table: a campaign needs at least one scenario")]
    NoGrid { origin: String },
    /// The file cannot be read.
    #[error("{origin}: {source}")]
    Read {
        origin: String,
        #[source]
        source: std::io::Error,
    },
}

/// A number or a list of them (`value = 2.0` or `value = [2.0, 5.0]`).
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
enum OneOrMany<T> {
    One(T),
    Many(Vec<T>),
}

impl<T: Clone> OneOrMany<T> {
    fn to_vec(&self) -> Vec<T> {
        match self {
            OneOrMany::One(x) => vec![x.clone()],
            OneOrMany::Many(v) => v.clone(),
        }
    }
}

/// A number written as an integer or a float (`duration = 20` or `20.0`).
#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(untagged)]
enum Number {
    Int(i64),
    Float(f64),
}

impl Number {
    fn get(self) -> f64 {
        match self {
            Number::Int(i) => i as f64,
            Number::Float(x) => x,
        }
    }
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawCampaign {
    name: Spanned<String>,
    duration: Spanned<Number>,
    step: Spanned<OneOrMany<Number>>,
    start: Spanned<String>,
    controller: Option<BTreeMap<Spanned<String>, Spanned<toml::Value>>>,
    plant: Option<BTreeMap<Spanned<String>, Spanned<toml::Value>>>,
    grid: Option<Vec<Spanned<RawGrid>>>,
}

#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
struct RawGrid {
    kind: Spanned<OneOrMany<String>>,
    joint: Option<Spanned<OneOrMany<i64>>>,
    value: Option<Spanned<OneOrMany<Number>>>,
    time: Option<Spanned<OneOrMany<Number>>>,
    rate: Option<Spanned<OneOrMany<Number>>>,
    count: Option<Spanned<i64>>,
}

/// Where the arm starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Start {
    /// On the paper reference: q0 = q_ref(0) = 0, qd0 = qd_ref(0) = (0, -omega, 0).
    Reference,
    /// At rest at q0 (0 unless `[plant]` sets `q0[i]`) while the reference moves.
    Rest,
}

/// An actuator fault's kind.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FaultKind {
    /// δτ = value (N.m).
    Bias,
    /// δτ = value · τ0.
    Gain,
}

impl FaultKind {
    /// The name in the campaign file, the CSV and the plant's `fault[i].kind` items.
    pub fn name(self) -> &'static str {
        match self {
            FaultKind::Bias => "bias",
            FaultKind::Gain => "gain",
        }
    }
}

/// One injected fault.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fault {
    pub kind: FaultKind,
    /// Actuator 1..3.
    pub joint: usize,
    pub value: f64,
    /// Onset, s.
    pub time: f64,
    /// ψ of 1 - exp(-ψ (t - time)), 1/s; None: the plant's default (abrupt).
    pub rate: Option<f64>,
}

/// One scenario of a campaign: a fault, or none (a healthy run).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scenario {
    /// 0-based position in the expansion of the grids (file order).
    pub id: usize,
    pub fault: Option<Fault>,
}

/// A parameter of a `[controller]` or `[plant]` table, with its line.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    pub name: String,
    /// The value as the master's `set_by_name` takes it (number, item, true/false).
    pub value: String,
    pub line: usize,
}

/// A parsed and checked campaign file.
#[derive(Clone, Debug, PartialEq)]
pub struct Campaign {
    pub name: String,
    pub duration: f64,
    /// The step pattern: communication step k is `steps[k % steps.len()]`.
    pub steps: Vec<f64>,
    pub start: Start,
    pub controller: Vec<Parameter>,
    pub plant: Vec<Parameter>,
    pub scenarios: Vec<Scenario>,
    /// The file's text (a resumed campaign must be the same campaign).
    pub source: String,
    /// The file name used in messages.
    pub origin: String,
}

/// Line (1-based) of a byte offset.
fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

struct Ctx<'a> {
    text: &'a str,
    origin: &'a str,
}

impl Ctx<'_> {
    fn err(&self, key: &str, span: Range<usize>, what: impl std::fmt::Display) -> SpecError {
        SpecError::Key {
            origin: self.origin.to_string(),
            line: line_of(self.text, span.start),
            key: key.to_string(),
            what: what.to_string(),
        }
    }

    /// The value of `items` named `text`, the text of `key` at `span`; else the error
    /// that `text` `refused` (what the key takes).
    fn item<T: Copy>(
        &self,
        key: &str,
        span: Range<usize>,
        text: &str,
        items: &[(&str, T)],
        refused: &str,
    ) -> Result<T, SpecError> {
        items
            .iter()
            .find(|(name, _)| *name == text)
            .map(|(_, value)| *value)
            .ok_or_else(|| self.err(key, span, format!("`{text}` {refused}")))
    }
}

/// Plant parameters a campaign sets itself, per scenario.
fn owned_by_grid(name: &str) -> bool {
    name == "fault_scenario" || name.starts_with("fault[")
}

fn finite_list(
    c: &Ctx,
    key: &str,
    v: &Spanned<OneOrMany<Number>>,
    ok: impl Fn(f64) -> bool,
    rule: &str,
) -> Result<Vec<f64>, SpecError> {
    let list: Vec<f64> = v.get_ref().to_vec().into_iter().map(Number::get).collect();
    if list.is_empty() {
        return Err(c.err(key, v.span(), "empty list: the grid would have no scenario"));
    }
    for x in &list {
        if !x.is_finite() || !ok(*x) {
            return Err(c.err(key, v.span(), format!("{x} is not {rule}")));
        }
    }
    Ok(list)
}

fn parameters(
    c: &Ctx,
    table: &str,
    raw: Option<BTreeMap<Spanned<String>, Spanned<toml::Value>>>,
) -> Result<Vec<Parameter>, SpecError> {
    let mut out = Vec::new();
    for (k, v) in raw.unwrap_or_default() {
        let name = k.get_ref().clone();
        let key = format!("{table}.{name}");
        let value = match v.get_ref() {
            toml::Value::String(s) => s.clone(),
            toml::Value::Integer(i) => i.to_string(),
            toml::Value::Float(x) if x.is_finite() => format!("{x:?}"),
            toml::Value::Boolean(b) => b.to_string(),
            other => {
                return Err(c.err(
                    &key,
                    v.span(),
                    format!(
                        "{other} is not a parameter value (a finite number, an item name or true/false)"
                    ),
                ))
            }
        };
        out.push(Parameter {
            name,
            value,
            line: line_of(c.text, k.span().start),
        });
    }
    // File order, so that messages and the order of the sets follow the file.
    out.sort_by_key(|p| p.line);
    Ok(out)
}

impl Campaign {
    /// Parses and checks a campaign file's text; `origin` names it in messages.
    pub fn parse(text: &str, origin: &str) -> Result<Campaign, SpecError> {
        let c = Ctx { text, origin };
        let raw: RawCampaign = toml::from_str(text).map_err(|e| SpecError::Syntax {
            origin: origin.to_string(),
            line: e.span().map(|s| line_of(text, s.start)),
            message: e.message().trim_end().to_string(),
        })?;
        let name = raw.name.get_ref().trim().to_string();
        if name.is_empty() {
            return Err(c.err("name", raw.name.span(), "empty name"));
        }
        let duration = raw.duration.get_ref().get();
        if !(duration.is_finite() && duration > 0.0) {
            return Err(c.err(
                "duration",
                raw.duration.span(),
                format!("{duration} is not a positive number of seconds"),
            ));
        }
        let steps: Vec<f64> = raw
            .step
            .get_ref()
            .to_vec()
            .into_iter()
            .map(Number::get)
            .collect();
        if steps.is_empty() {
            return Err(c.err("step", raw.step.span(), "empty list of steps"));
        }
        for h in &steps {
            if !(h.is_finite() && *h > 0.0 && *h <= duration) {
                return Err(c.err(
                    "step",
                    raw.step.span(),
                    format!("{h} is not a step in (0, duration]"),
                ));
            }
        }
        let start = c.item(
            "start",
            raw.start.span(),
            raw.start.get_ref(),
            &[("reference", Start::Reference), ("rest", Start::Rest)],
            "is neither `reference` nor `rest`",
        )?;
        let controller = parameters(&c, "controller", raw.controller)?;
        let plant = parameters(&c, "plant", raw.plant)?;
        for p in &plant {
            let key = format!("plant.{}", p.name);
            let at = |what: &str| SpecError::Key {
                origin: origin.to_string(),
                line: p.line,
                key: key.clone(),
                what: what.to_string(),
            };
            if owned_by_grid(&p.name) {
                return Err(at("the grid sets the faults of every scenario"));
            }
            if start == Start::Reference
                && (p.name.starts_with("q0[") || p.name.starts_with("qd0["))
            {
                return Err(at(
                    "`start = \"reference\"` sets the initial state (use `start = \"rest\"` for q0)",
                ));
            }
        }
        let grids = raw.grid.unwrap_or_default();
        if grids.is_empty() {
            return Err(SpecError::NoGrid {
                origin: origin.to_string(),
            });
        }
        let mut scenarios = Vec::new();
        for g in &grids {
            let gspan = g.span();
            let g = g.get_ref();
            let kinds = g.kind.get_ref().to_vec();
            if kinds.is_empty() {
                return Err(c.err("grid.kind", g.kind.span(), "empty list of kinds"));
            }
            let healthy = kinds.iter().any(|k| k == "none");
            if healthy {
                if kinds.len() > 1 {
                    return Err(c.err(
                        "grid.kind",
                        g.kind.span(),
                        "`none` (healthy runs) goes into a [[grid]] of its own, with `count`",
                    ));
                }
                for (key, present) in [
                    ("joint", g.joint.as_ref().map(|s| s.span())),
                    ("value", g.value.as_ref().map(|s| s.span())),
                    ("time", g.time.as_ref().map(|s| s.span())),
                    ("rate", g.rate.as_ref().map(|s| s.span())),
                ] {
                    if let Some(span) = present {
                        return Err(c.err(
                            &format!("grid.{key}"),
                            span,
                            "not a key of a healthy grid (`kind = \"none\"` takes only `count`)",
                        ));
                    }
                }
                let count = g.count.as_ref().ok_or_else(|| {
                    c.err(
                        "grid.count",
                        gspan.clone(),
                        "missing: a healthy grid says how many runs",
                    )
                })?;
                if *count.get_ref() < 1 {
                    return Err(c.err(
                        "grid.count",
                        count.span(),
                        format!("{} is not a positive count", count.get_ref()),
                    ));
                }
                for _ in 0..*count.get_ref() {
                    scenarios.push(Scenario {
                        id: scenarios.len(),
                        fault: None,
                    });
                }
                continue;
            }
            let mut fault_kinds = Vec::new();
            for k in &kinds {
                fault_kinds.push(c.item(
                    "grid.kind",
                    g.kind.span(),
                    k,
                    &[("bias", FaultKind::Bias), ("gain", FaultKind::Gain)],
                    "is not a kind (bias, gain or none)",
                )?);
            }
            if let Some(count) = &g.count {
                return Err(c.err(
                    "grid.count",
                    count.span(),
                    "only a healthy grid (`kind = \"none\"`) has a count",
                ));
            }
            let need = |key: &str, v: Option<&Spanned<OneOrMany<Number>>>| {
                v.cloned().ok_or_else(|| {
                    c.err(
                        &format!("grid.{key}"),
                        gspan.clone(),
                        "missing in a grid of faults",
                    )
                })
            };
            let joint_raw = g
                .joint
                .as_ref()
                .ok_or_else(|| c.err("grid.joint", gspan.clone(), "missing in a grid of faults"))?;
            let joints = joint_raw.get_ref().to_vec();
            if joints.is_empty() {
                return Err(c.err(
                    "grid.joint",
                    joint_raw.span(),
                    "empty list: the grid would have no scenario",
                ));
            }
            for j in &joints {
                if !(1..=3).contains(j) {
                    return Err(c.err(
                        "grid.joint",
                        joint_raw.span(),
                        format!("{j} is not a joint (1, 2 or 3)"),
                    ));
                }
            }
            let values = finite_list(
                &c,
                "grid.value",
                &need("value", g.value.as_ref())?,
                |_| true,
                "finite",
            )?;
            let times = finite_list(
                &c,
                "grid.time",
                &need("time", g.time.as_ref())?,
                |t| (0.0..duration).contains(&t),
                "an onset in [0, duration)",
            )?;
            let rates: Vec<Option<f64>> = match &g.rate {
                None => vec![None],
                Some(r) => finite_list(&c, "grid.rate", r, |x| x > 0.0, "a positive rate (1/s)")?
                    .into_iter()
                    .map(Some)
                    .collect(),
            };
            for kind in &fault_kinds {
                for joint in &joints {
                    for value in &values {
                        for time in &times {
                            for rate in &rates {
                                scenarios.push(Scenario {
                                    id: scenarios.len(),
                                    fault: Some(Fault {
                                        kind: *kind,
                                        joint: *joint as usize,
                                        value: *value,
                                        time: *time,
                                        rate: *rate,
                                    }),
                                });
                            }
                        }
                    }
                }
            }
        }
        Ok(Campaign {
            name,
            duration,
            steps,
            start,
            controller,
            plant,
            scenarios,
            source: text.to_string(),
            origin: origin.to_string(),
        })
    }

    /// Reads and parses a campaign file.
    pub fn load(path: &std::path::Path) -> Result<Campaign, SpecError> {
        let text = std::fs::read_to_string(path).map_err(|source| SpecError::Read {
            origin: path.display().to_string(),
            source,
        })?;
        Campaign::parse(&text, &path.display().to_string())
    }

    /// The controller's `omega` as the campaign sets it (for the start on the reference).
    pub fn omega(&self) -> f64 {
        self.controller
            .iter()
            .rev()
            .find(|p| p.name == "omega")
            .and_then(|p| p.value.parse::<f64>().ok())
            .unwrap_or(std::f64::consts::PI / 5.0)
    }

    /// The plant parameters of one scenario: the campaign's `[plant]`, the start, the fault.
    pub fn plant_parameters(&self, s: &Scenario) -> Vec<(String, String)> {
        let mut p: Vec<(String, String)> = self
            .plant
            .iter()
            .map(|p| (p.name.clone(), p.value.clone()))
            .collect();
        if self.start == Start::Reference {
            p.push(("qd0[2]".into(), format!("{:?}", -self.omega())));
        }
        match &s.fault {
            None => p.push(("fault_scenario".into(), "none".into())),
            Some(f) => {
                p.push(("fault_scenario".into(), "custom".into()));
                let j = f.joint;
                p.push((format!("fault[{j}].kind"), f.kind.name().into()));
                p.push((format!("fault[{j}].value"), format!("{:?}", f.value)));
                p.push((format!("fault[{j}].time"), format!("{:?}", f.time)));
                if let Some(r) = f.rate {
                    p.push((format!("fault[{j}].rate"), format!("{r:?}")));
                }
            }
        }
        p
    }

    /// The controller parameters of every scenario.
    pub fn controller_parameters(&self) -> Vec<(String, String)> {
        self.controller
            .iter()
            .map(|p| (p.name.clone(), p.value.clone()))
            .collect()
    }

    /// Communication points: t_k for k = 0..n and the step h_k from each (the pattern's
    /// size; the last one shortened to end on the duration). t_k is computed, not
    /// summed: k h for one step (the grid of the project's other closed loops, to the
    /// bit), whole periods plus the pattern's prefix for a pattern.
    pub fn communication_points(&self) -> Vec<(f64, f64)> {
        let period: f64 = self.steps.iter().sum();
        let mut prefix = Vec::with_capacity(self.steps.len());
        let mut acc = 0.0;
        for h in &self.steps {
            prefix.push(acc);
            acc += h;
        }
        let n = self.steps.len();
        let time = |k: usize| {
            if n == 1 {
                k as f64 * self.steps[0]
            } else {
                (k / n) as f64 * period + prefix[k % n]
            }
        };
        let mut points = Vec::new();
        let mut k = 0;
        loop {
            let t = time(k);
            let next = time(k + 1);
            // The same tolerance as `cosim::closed_loop::Scenario::steps`.
            if next >= self.duration - 1e-9 * self.steps[k % n] {
                points.push((t, self.duration - t));
                break;
            }
            // The step as written (not next - t): the master's h, as in run_fmus.
            points.push((t, self.steps[k % n]));
            k += 1;
        }
        points
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const HEAD: &str = "name = \"t\"\nduration = 1.0\nstep = 1e-3\nstart = \"reference\"\n";

    fn parse(body: &str) -> Result<Campaign, SpecError> {
        Campaign::parse(&format!("{HEAD}{body}"), "t.toml")
    }

    #[test]
    fn a_grid_is_the_product_of_its_lists() {
        let c = parse(
            "[[grid]]\nkind = [\"bias\", \"gain\"]\njoint = [1, 3]\nvalue = [1, 2.5, 4]\ntime = [0.5]\nrate = [2, 20]\n\n[[grid]]\nkind = \"none\"\ncount = 3\n",
        )
        .expect("valid");
        assert_eq!(c.scenarios.len(), 2 * 2 * 3 * 2 + 3);
        assert!(c.scenarios.iter().enumerate().all(|(i, s)| s.id == i));
        let f = c.scenarios[0].fault.expect("a fault");
        assert_eq!(
            (f.kind, f.joint, f.value, f.time, f.rate),
            (FaultKind::Bias, 1, 1.0, 0.5, Some(2.0))
        );
        assert_eq!(c.scenarios[1].fault.expect("a fault").rate, Some(20.0));
        let last_fault = c.scenarios[23].fault.expect("a fault");
        assert_eq!(
            (last_fault.kind, last_fault.joint, last_fault.value),
            (FaultKind::Gain, 3, 4.0)
        );
        assert!(c.scenarios[24..].iter().all(|s| s.fault.is_none()));
    }

    #[test]
    fn refusals_name_the_key_and_the_line() {
        let grid = "[[grid]]\nkind = \"bias\"\njoint = 1\nvalue = 1\ntime = 0.5\n";
        for (body, want) in [
            (
                format!("colour = 3\n{grid}"),
                "line 5: unknown field `colour`",
            ),
            (
                format!("{grid}speed = 2\n"),
                "line 10: unknown field `speed`",
            ),
            (
                "[[grid]]\nkind = \"bias\"\njoint = [4]\nvalue = 1\ntime = 0.5\n".into(),
                "line 7: `grid.joint`: 4 is not a joint",
            ),
            (
                "[[grid]]\nkind = \"bias\"\njoint = 1\nvalue = []\ntime = 0.5\n".into(),
                "line 8: `grid.value`: empty list",
            ),
            (
                "[[grid]]\nkind = \"bias\"\njoint = 1\nvalue = 1\ntime = [2.0]\n".into(),
                "line 9: `grid.time`: 2 is not an onset in [0, duration)",
            ),
            (
                "[[grid]]\nkind = \"bias\"\njoint = 1\nvalue = 1\ntime = 0.5\nrate = [-1]\n".into(),
                "line 10: `grid.rate`: -1 is not a positive rate",
            ),
            (
                "[[grid]]\nkind = \"drift\"\njoint = 1\nvalue = 1\ntime = 0.5\n".into(),
                "line 6: `grid.kind`: `drift` is not a kind",
            ),
            (
                "[[grid]]\nkind = \"none\"\ncount = 0\n".into(),
                "line 7: `grid.count`: 0 is not a positive count",
            ),
            (
                "[[grid]]\nkind = \"none\"\ncount = 2\njoint = 1\n".into(),
                "line 8: `grid.joint`: not a key of a healthy grid",
            ),
            (
                "[[grid]]\nkind = \"bias\"\njoint = 1\ntime = 0.5\n".into(),
                "line 5: `grid.value`: missing",
            ),
            (
                format!("[plant]\nfault_scenario = \"paper1\"\n{grid}"),
                "line 6: `plant.fault_scenario`: the grid sets",
            ),
            (
                format!("[controller]\nK1 = [1]\n{grid}"),
                "line 6: `controller.K1`: [1] is not a parameter value",
            ),
            ("".into(), "no [[grid]] table"),
        ] {
            let e = parse(&body).expect_err(&body).to_string();
            assert!(e.contains(want), "{e:?} does not contain {want:?}");
            assert!(e.starts_with("t.toml"), "{e}");
        }
        // Whole documents: the header's own keys.
        for (text, want) in [
            (
                "name = \"t\"\nduration = -1\nstep = 1e-3\nstart = \"rest\"\n",
                "line 2: `duration`",
            ),
            (
                "name = \"t\"\nduration = 1\nstep = [1e-3, 0]\nstart = \"rest\"\n",
                "line 3: `step`: 0 is not a step",
            ),
            (
                "name = \"t\"\nduration = 1\nstep = 1e-3\nstart = \"moving\"\n",
                "line 4: `start`",
            ),
            (
                "name = \"t\"\nstep = 1e-3\nstart = \"rest\"\n[[grid]]\nkind=\"none\"\ncount=1\n",
                "missing field `duration`",
            ),
        ] {
            let e = Campaign::parse(text, "t.toml").expect_err(text).to_string();
            assert!(e.contains(want), "{e:?} does not contain {want:?}");
        }
    }

    #[test]
    fn a_step_pattern_repeats_and_ends_on_the_duration() {
        let c = Campaign::parse(
            "name = \"t\"\nduration = 0.0105\nstep = [1e-3, 2e-3]\nstart = \"rest\"\n[[grid]]\nkind = \"none\"\ncount = 1\n",
            "t.toml",
        )
        .expect("valid");
        let p = c.communication_points();
        let want = [0.0, 1e-3, 3e-3, 4e-3, 6e-3, 7e-3, 9e-3, 1e-2];
        assert_eq!(p.len(), want.len());
        for ((t, h), w) in p.iter().zip(want) {
            assert!((t - w).abs() < 1e-15 && *h > 0.0, "{t} vs {w}");
        }
        let (t, h) = *p.last().expect("points");
        assert!((t + h - 0.0105).abs() < 1e-15);
        let one = parse("[[grid]]\nkind = \"none\"\ncount = 1\n").expect("valid");
        let p = one.communication_points();
        assert_eq!(p.len(), 1000);
        assert!(p
            .iter()
            .enumerate()
            .all(|(k, (t, _))| *t == k as f64 * 1e-3));
    }
}
