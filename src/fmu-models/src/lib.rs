//! The two FMUs as [`fmi2_export::Model`]s: which variables each declares, and how
//! they map onto the physics (`puma560`) and the control laws (`ftc`). No FMI code
//! lives here; the cdylib crates only export these models.

pub mod aftc;
pub mod puma;

pub use aftc::AftcFmu;
pub use puma::Puma560Fmu;

use fmi2_export::{Start, Unit, Variable};

pub const AUTHOR: &str = "puma560-ftc-fmu contributors";
pub const LICENSE: &str = "MIT OR Apache-2.0";
pub const COPYRIGHT: &str = "Copyright the puma560-ftc-fmu contributors";

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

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

/// Value references of a per-joint vector `name[1..3]`.
pub const fn joints(first: u32) -> [u32; 3] {
    [first, first + 1, first + 2]
}

/// The three scalar variables `name[1]`, `name[2]`, `name[3]` of a per-joint vector;
/// `make` gets the element's name, value reference and joint number.
pub fn per_joint(
    name: &str,
    vr: [u32; 3],
    make: impl Fn(String, u32, usize) -> Variable,
) -> Vec<Variable> {
    (0..3)
        .map(|i| make(format!("{name}[{}]", i + 1), vr[i], i + 1))
        .collect()
}

/// The element names `name[1]`, `name[2]`, `name[3]`.
pub fn element_names(name: &str) -> Vec<String> {
    (1..=3).map(|i| format!("{name}[{i}]")).collect()
}

/// A fixed Real parameter.
pub fn real_parameter(
    name: impl Into<String>,
    vr: u32,
    start: f64,
    unit: Option<&'static str>,
    description: impl Into<String>,
) -> Variable {
    let v = Variable::real(name, vr)
        .parameter(Start::Real(start))
        .describe(description);
    match unit {
        Some(u) => v.unit(u),
        None => v,
    }
}

/// Reads a per-joint vector from the values.
pub fn vec3(values: &fmi2_export::Values, vr: [u32; 3]) -> nalgebra::Vector3<f64> {
    nalgebra::Vector3::from(values.real3(vr))
}

/// Writes a per-joint vector to the values.
pub fn set_vec3(values: &mut fmi2_export::Values, vr: [u32; 3], x: &nalgebra::Vector3<f64>) {
    values.set_real3(vr, [x[0], x[1], x[2]]);
}
