//! Arguments both versions' drivers pass the same way: instance names and
//! identities (GUID, instantiation token) as C strings or null, the categories of SetDebugLogging, the experiment (FMI 2.0's fmi2SetupExperiment,
//! FMI 3.0's fmi3EnterInitializationMode).

use super::entropy::{wild_real, HUGE_COUNTS};
use super::recorder::CATEGORIES;
use super::Entropy;
use std::ffi::{c_char, CString};
use std::ptr::null;

/// An instance name: valid, or (by `choice`) null, empty or not UTF-8 (which clears
/// `valid`), or with printf directives (which must not be interpreted).
pub fn instance_name(choice: usize, valid: &mut bool) -> Option<Vec<u8>> {
    match choice {
        0 => {
            *valid = false;
            None
        }
        1 => {
            *valid = false;
            Some(Vec::new())
        }
        2 => {
            *valid = false;
            Some(vec![0xff, 0xfe, b'x'])
        }
        3 => Some(b"100%% %s %n %d".to_vec()),
        _ => Some(b"adversary".to_vec()),
    }
}

/// The identity an instantiation passes (FMI 2.0's GUID, FMI 3.0's instantiation
/// token): the FMU's own `own`, or (by `choice`) null, another FMU's (`foreign`),
/// the own one with a trailing space or an empty one, which clear `valid`.
pub fn identity(choice: usize, own: &str, foreign: &str, valid: &mut bool) -> Option<String> {
    let identity = match choice {
        0 => None,
        1 => Some(foreign.to_string()),
        2 => Some(format!("{own} ")),
        3 => Some(String::new()),
        _ => Some(own.to_string()),
    };
    *valid &= identity.as_deref() == Some(own);
    identity
}

/// A string argument of an instantiation as C gets it: a C string, or null.
pub struct CArg(Option<CString>);

impl CArg {
    /// The bytes (which hold no NUL) as a C string, or null.
    pub fn new(bytes: Option<impl Into<Vec<u8>>>) -> Self {
        CArg(bytes.map(|b| CString::new(b).expect("no NUL")))
    }
    pub fn ptr(&self) -> *const c_char {
        self.0.as_ref().map_or(null(), |c| c.as_ptr())
    }
}

impl std::fmt::Debug for CArg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

/// The categories of a SetDebugLogging call: known names, an unknown one, a NULL entry.
pub struct Categories {
    pub names: Vec<Option<CString>>,
    ptrs: Vec<*const c_char>,
}

impl Categories {
    pub fn pick(e: &mut impl Entropy) -> Self {
        let names: Vec<Option<CString>> = (0..e.below(4))
            .map(|_| match e.below(10) {
                8 => Some(CString::new("logNothing").expect("no NUL")),
                9 => None,
                k => Some(CString::new(CATEGORIES[k % 6]).expect("no NUL")),
            })
            .collect();
        let ptrs = names
            .iter()
            .map(|n| n.as_ref().map_or(null(), |c| c.as_ptr()))
            .collect();
        Categories { names, ptrs }
    }

    /// nCategories and categories: as they are, null, or a huge count with null.
    pub fn arguments(&self, e: &mut impl Entropy) -> (usize, *const *const c_char) {
        match e.below(10) {
            0 => (HUGE_COUNTS[e.below(3)], null()),
            1 if !self.ptrs.is_empty() => (self.ptrs.len(), null()),
            _ => (
                self.ptrs.len(),
                if self.ptrs.is_empty() && e.chance(50) {
                    null()
                } else {
                    self.ptrs.as_ptr()
                },
            ),
        }
    }

    /// No categories at all, or only known ones.
    pub fn valid(&self, n: usize, ptr: *const *const c_char) -> bool {
        n == 0
            || !ptr.is_null()
                && self.names.iter().all(|c| {
                    c.as_ref()
                        .is_some_and(|c| CATEGORIES.iter().any(|k| k.as_bytes() == c.to_bytes()))
                })
    }

    /// What an accepted call switched (all categories when none are named).
    pub fn apply(&self, enabled: &mut [bool; 6], n: usize, on: bool) {
        if n == 0 {
            *enabled = [on; 6];
        } else {
            for c in self.names.iter().flatten() {
                if let Some(k) = CATEGORIES.iter().position(|k| k.as_bytes() == c.to_bytes()) {
                    enabled[k] = on;
                }
            }
        }
    }
}

/// The tolerance, start and stop time of an experiment.
#[derive(Clone, Copy, Debug)]
pub struct Experiment {
    pub tol_defined: bool,
    pub tol: f64,
    pub start: f64,
    pub stop_defined: bool,
    pub stop: f64,
}

impl Experiment {
    /// Times of the models' experiments in legal calls (`sequence`: 30 s from the
    /// start), wild ones otherwise.
    pub fn pick(e: &mut impl Entropy, sequence: bool) -> Self {
        let legal = sequence || e.chance(60);
        let tol_defined = e.chance(50);
        let tol = if legal { 1e-6 } else { wild_real(e) };
        let start = if legal {
            e.pick(&[0.0, 0.0, 1.5, -2.0, 9.99])
        } else {
            wild_real(e)
        };
        let stop_defined = e.chance(50);
        let stop = if sequence {
            start + 30.0
        } else if legal {
            start + e.pick(&[0.05, 1.0, 0.0, 30.0])
        } else {
            wild_real(e)
        };
        Experiment {
            tol_defined,
            tol,
            start,
            stop_defined,
            stop,
        }
    }

    /// A positive finite tolerance, a finite start, a stop not before it.
    pub fn valid(&self) -> bool {
        (!self.tol_defined || self.tol.is_finite() && self.tol > 0.0)
            && self.start.is_finite()
            && (!self.stop_defined || self.stop.is_finite() && self.stop >= self.start)
    }

    pub fn stop_time(&self) -> Option<f64> {
        self.stop_defined.then_some(self.stop)
    }

    pub fn describe(&self) -> String {
        format!(
            "tol {}/{:e}, start {:e}, stop {}/{:e}",
            self.tol_defined, self.tol, self.start, self.stop_defined, self.stop
        )
    }
}
