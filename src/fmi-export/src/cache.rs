//! The one per-process cache of an FMU binary, its [`Description`], and its release
//! when the binary is unloaded.
//!
//! A master that loads the library, runs, frees and `dlclose`s it for every run
//! (fmpy's `simulate_fmu` in a parameter sweep) unmaps the binary's static memory, but
//! whatever the binary allocated on the heap stays: a description kept for the life
//! of the process (a `OnceLock`) would leak about 100 KiB per load. So the
//! description is built on first use and freed by the binary's destructor
//! (`export_fmi2!` puts [`DescriptionCache::release`] in `.fini_array`, which runs at
//! `dlclose` and at process exit).
//!
//! It is freed only when nothing points into it any more: every instance and every
//! FMU state holds a reference (counted in [`Description`]); a master that unloads
//! the library while one of them is still alive (a state it never freed) keeps the
//! description, as before, rather than leaving that pointer dangling. Building it
//! again per instance would be the alternative; it would cost every fmi2Instantiate
//! a rebuild and leave FMU states referring to a freed description.

use crate::description::Description;
use std::sync::atomic::{AtomicPtr, Ordering};

/// A description that counts the instances and FMU states referring to it (the FMI
/// 2.0 [`Description`], and the FMI 3.0 layer's, which counts through its own).
pub trait CountsUsers {
    fn users(&self) -> usize;
}

impl CountsUsers for Description {
    fn users(&self) -> usize {
        Description::users(self)
    }
}

/// A lazily built, explicitly released description (a static of the FMU binary).
pub struct DescriptionCache<D = Description> {
    description: AtomicPtr<D>,
}

impl<D: CountsUsers> Default for DescriptionCache<D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<D: CountsUsers> DescriptionCache<D> {
    pub const fn new() -> Self {
        DescriptionCache {
            description: AtomicPtr::new(std::ptr::null_mut()),
        }
    }

    /// The description, built by `build` on the first call. Two threads that both
    /// find it missing both build it; one keeps its copy, the other drops its own.
    pub fn get(&self, build: fn() -> D) -> &'static D {
        let current = self.description.load(Ordering::Acquire);
        if !current.is_null() {
            // SAFETY: set below from a leaked Box, freed only by `release`.
            return unsafe { &*current };
        }
        let fresh = Box::into_raw(Box::new(build()));
        match self.description.compare_exchange(
            std::ptr::null_mut(),
            fresh,
            Ordering::AcqRel,
            Ordering::Acquire,
        ) {
            // SAFETY: `fresh` is ours and now published; freed only by `release`.
            Ok(_) => unsafe { &*fresh },
            Err(existing) => {
                // SAFETY: `fresh` was never published.
                drop(unsafe { Box::from_raw(fresh) });
                // SAFETY: as above.
                unsafe { &*existing }
            }
        }
    }

    /// Frees the description unless an instance or FMU state still refers to it;
    /// returns whether it was freed (or had never been built).
    ///
    /// # Safety
    /// Only when the binary is being unloaded (its destructor): no FMI call may be
    /// running or follow, and no `&'static Description` obtained from [`Self::get`]
    /// may be used afterwards except through a live instance or state (which keeps
    /// the description).
    pub unsafe fn release(&self) -> bool {
        let current = self.description.load(Ordering::Acquire);
        if current.is_null() {
            return true;
        }
        if (*current).users() != 0 {
            return false;
        }
        if self
            .description
            .compare_exchange(
                current,
                std::ptr::null_mut(),
                Ordering::AcqRel,
                Ordering::Acquire,
            )
            .is_ok()
        {
            drop(Box::from_raw(current));
        }
        true
    }
}

/// The description of an FMU binary, `fn description() -> &'static $ty`: built by
/// `$build` on first use, immutable afterwards and freed when the binary is unloaded
/// (a destructor in `.fini_array`, run at `dlclose` and at process exit) when no
/// instance or FMU state refers to it. Used by `export_fmi2!` and `export_fmi3!`.
#[doc(hidden)]
#[macro_export]
macro_rules! description_cache {
    ($ty:ty, $build:path) => {
        static DESCRIPTION: $crate::cache::DescriptionCache<$ty> =
            $crate::cache::DescriptionCache::new();

        pub fn description() -> &'static $ty {
            DESCRIPTION.get($build)
        }

        /// The binary's destructor: frees the description when nothing uses it.
        extern "C" fn release_description() {
            // SAFETY: runs while the binary is unloaded, when no FMI call runs.
            let _ = std::panic::catch_unwind(|| unsafe { DESCRIPTION.release() });
        }

        #[cfg(target_os = "linux")]
        #[used]
        #[link_section = ".fini_array"]
        static RELEASE_DESCRIPTION: extern "C" fn() = release_description;
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_model::ModelDefinition;

    fn definition() -> ModelDefinition {
        ModelDefinition {
            model_identifier: "Cached",
            model_name: "Cached",
            description: "a model without variables",
            author: "",
            version: "1",
            copyright: "",
            license: "",
            default_experiment: None,
            units: Vec::new(),
            enumerations: Vec::new(),
            variables: Vec::new(),
            documentation_html: String::new(),
        }
    }

    fn build() -> Description {
        Description::new(definition()).expect("valid")
    }

    #[test]
    fn built_once_kept_while_used_released_when_not() {
        let cache = DescriptionCache::new();
        let a = cache.get(build);
        let b = cache.get(build);
        assert!(std::ptr::eq(a, b));
        a.add_user();
        // SAFETY: nothing uses the description after a successful release.
        assert!(!unsafe { cache.release() });
        assert!(std::ptr::eq(cache.get(build), a));
        a.remove_user();
        assert!(unsafe { cache.release() });
        // Built again on the next use.
        let c = cache.get(build);
        assert_eq!(c.users(), 0);
        assert!(unsafe { cache.release() });
        assert!(unsafe { cache.release() });
    }
}
