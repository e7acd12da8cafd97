//! Counting the heap allocations of the current thread, for the no-allocation tests
//! (`tests/no_alloc.rs`, `tests/fmi3_no_alloc.rs`): a test binary installs
//! [`Counting`] as its `#[global_allocator]` and measures a closure with
//! [`allocations_of`]. A dlopened FMU binary allocates through its own (system)
//! allocator, which this counter cannot see: the tests drive the models in process.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting the allocations made on a thread while
/// [`allocations_of`] runs there.
pub struct Counting;

thread_local! {
    static COUNTING: Cell<bool> = const { Cell::new(false) };
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn note() {
    let _ = COUNTING.try_with(|on| {
        if on.get() {
            let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        }
    });
}

// SAFETY: forwards to the system allocator; the counting touches only
// const-initialized thread-locals, which never allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note();
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        note();
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note();
        System.realloc(ptr, layout, new_size)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

/// Runs `f` and returns how many allocations it made on this thread (0 unless the
/// binary's global allocator is [`Counting`]).
pub fn allocations_of(f: impl FnOnce()) -> usize {
    ALLOCATIONS.with(|n| n.set(0));
    COUNTING.with(|on| on.set(true));
    f();
    COUNTING.with(|on| on.set(false));
    ALLOCATIONS.with(|n| n.get())
}

/// The check of a closed loop measured with [`allocations_of`]: `allocations` in
/// `steps` steps must be none, and the controller must have raised its fault flag
/// (`detections` times), so that the loop measured is the one that diagnoses.
#[track_caller]
pub fn assert_closed_loop_allocates_nothing(allocations: usize, steps: usize, detections: usize) {
    assert!(detections > 0, "the fault on actuator 1 was never detected");
    assert_eq!(
        allocations, 0,
        "{allocations} allocations in {steps} steps after initialization"
    );
}
