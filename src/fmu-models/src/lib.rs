//! The two FMUs as [`fmi_model::Model`]s: which variables each declares, and how
//! they map onto the physics (`puma560`) and the control laws (`ftc`). No FMI code
//! lives here; the cdylib crates only export these models.

pub mod aftc;
pub mod puma;

pub use aftc::AftcFmu;
pub use puma::Puma560Fmu;

use fmi_model::{EnumerationType, ModelDefinition, Real, Unit, Values, Var, Variable};

pub const AUTHOR: &str = "puma560-ftc-fmu contributors";
pub const LICENSE: &str = "MIT OR Apache-2.0";
pub const COPYRIGHT: &str = "Copyright the puma560-ftc-fmu contributors";

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

/// A model's definition: its identity, the project's authorship and license, the
/// default experiment of the study (0 to 30 s at 1 ms), the units, and its declared
/// variables with the enumeration types they use.
pub fn definition(
    model_identifier: &'static str,
    description: &'static str,
    (variables, enumerations): (Vec<Variable>, Vec<EnumerationType>),
    documentation_html: &str,
) -> ModelDefinition {
    ModelDefinition {
        model_identifier,
        model_name: model_identifier,
        description,
        author: AUTHOR,
        version: env!("CARGO_PKG_VERSION"),
        copyright: COPYRIGHT,
        license: LICENSE,
        default_experiment: Some((0.0, 30.0, 1e-3)),
        units: units(),
        enumerations,
        variables,
        documentation_html: documentation_html.to_string(),
    }
}

/// The units both FMUs use, with degrees as display units for angles.
pub fn units() -> Vec<Unit> {
    let unit = |name, kg, m, s, rad, display: Vec<(&'static str, f64)>| Unit {
        name,
        kg,
        m,
        s,
        rad,
        display,
    };
    vec![
        unit("rad", 0, 0, 0, 1, vec![("deg", DEG_PER_RAD)]),
        unit("rad/s", 0, 0, -1, 1, vec![("deg/s", DEG_PER_RAD)]),
        unit("rad/s2", 0, 0, -2, 1, vec![("deg/s2", DEG_PER_RAD)]),
        unit("N.m", 1, 2, -2, 0, vec![]),
        unit("s", 0, 0, 1, 0, vec![]),
        unit("1/s", 0, 0, -1, 0, vec![]),
    ]
}

/// The element names `name[1]`, `name[2]`, `name[3]`.
pub fn element_names(name: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{name}[{i}]")).collect()
}

/// Reads a per-joint vector from the values.
#[inline]
pub fn vec3(values: &Values, handles: [Var<Real>; 3]) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::from(values.get(handles))
}

/// Writes a per-joint vector to the values.
#[inline]
pub fn set_vec3(values: &mut Values, handles: [Var<Real>; 3], x: &nalgebra::Vector3<f64>) {
    values.set(handles, [x[0], x[1], x[2]]);
}

/// Checks that a model's definition is valid and declares the named variables (the
/// public names of the interface, a contract the importers' tests rely on).
#[cfg(test)]
fn assert_declares(
    definition: fmi_model::ModelDefinition,
    names: &[&str],
) -> fmi_export::Description {
    let d = fmi_export::Description::new(definition).expect("valid definition");
    for name in names {
        assert!(d.by_name(name).is_some(), "{name} missing");
    }
    d
}
