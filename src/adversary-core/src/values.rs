//! What the get and set calls of both versions share: the value references and
//! counts they pass (known ones, unknown ones, huge counts with null pointers), and
//! the buffers the values travel in (poisoned, so that a value the FMU did not write
//! shows; null when the call is meant to be refused).

use super::entropy::HUGE_COUNTS;
use super::Entropy;
use std::ptr::{null, null_mut};

/// The value references of one variable family: every known one, and one past the
/// largest (the first unknown one).
#[derive(Clone, Debug, Default)]
pub struct Family {
    pub known: Vec<u32>,
    pub end: u32,
}

impl Family {
    pub fn new(known: Vec<u32>) -> Self {
        let end = known.iter().map(|vr| vr + 1).max().unwrap_or(0);
        Family { known, end }
    }
}

/// The arguments of one get or set: the value references and what is null.
#[derive(Clone, Debug)]
pub struct Request {
    /// nValueReferences as passed (huge ones only with null pointers).
    pub n: usize,
    pub vrs: Vec<u32>,
    pub null_vr: bool,
    pub null_value: bool,
    pub huge: bool,
}

impl Request {
    /// Value references of `family` (sometimes unknown ones in illegal calls), or a
    /// huge count with null pointers.
    pub fn pick(e: &mut impl Entropy, legal: bool, family: &Family) -> Request {
        let huge = !legal && e.chance(3);
        let n = if huge {
            HUGE_COUNTS[e.below(3)]
        } else {
            match e.below(10) {
                0 => 0,
                1..=4 => 1,
                5 | 6 => 3,
                7 => family.known.len(),
                _ => e.below(9),
            }
        };
        let vrs = if huge {
            Vec::new()
        } else {
            let end = family.end;
            (0..n)
                .map(|_| {
                    if family.known.is_empty() || !legal && e.chance(4) {
                        [end, end + 7, u32::MAX, 1000][e.below(4)]
                    } else {
                        family.known[e.below(family.known.len())]
                    }
                })
                .collect()
        };
        Request {
            n,
            vrs,
            null_vr: huge || !legal && e.chance(5),
            null_value: huge || !legal && e.chance(5),
            huge,
        }
    }

    pub fn vr_ptr(&self) -> *const u32 {
        if self.null_vr {
            null()
        } else {
            self.vrs.as_ptr()
        }
    }

    pub fn describe(&self) -> String {
        format!(
            "n {}, vr {:?}{}, values null {}",
            self.n,
            self.vrs,
            if self.null_vr { " (null)" } else { "" },
            self.null_value
        )
    }
}

/// The value a set gives a variable that starts at `start`: the start value in legal
/// calls and half the others, a value scaled around it otherwise.
pub fn near_start(e: &mut impl Entropy, legal: bool, start: f64) -> f64 {
    if legal || e.chance(50) {
        start
    } else {
        start * e.uniform(0.5, 1.5)
    }
}

/// A buffer a get writes `len` values into, filled with `poison` first; or null.
pub struct Out<T> {
    pub values: Vec<T>,
    null: bool,
}

impl<T: Copy> Out<T> {
    pub fn new(len: usize, poison: T, null: bool) -> Self {
        Out {
            values: vec![poison; if null { 0 } else { len }],
            null,
        }
    }
    pub fn ptr(&mut self) -> *mut T {
        if self.null {
            null_mut()
        } else {
            self.values.as_mut_ptr()
        }
    }
}

/// The values a set passes (`values`), or null.
pub fn in_ptr<T>(values: &[T], is_null: bool) -> *const T {
    if is_null {
        null()
    } else {
        values.as_ptr()
    }
}
