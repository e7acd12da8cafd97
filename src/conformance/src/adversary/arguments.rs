//! Arguments both versions' drivers pass the same way: instance names and the
//! categories of SetDebugLogging.

use super::entropy::HUGE_COUNTS;
use super::recorder::CATEGORIES;
use super::Entropy;
use std::ffi::{c_char, CString};
use std::ptr::null;

/// An instance name: valid, or (by `choice`) null, empty or not UTF-8 (which clears
/// `valid`), or with printf directives (which must not be interpreted).
pub(crate) fn instance_name(choice: usize, valid: &mut bool) -> Option<Vec<u8>> {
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

/// The categories of a SetDebugLogging call: known names, an unknown one, a NULL entry.
pub(crate) struct Categories {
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
