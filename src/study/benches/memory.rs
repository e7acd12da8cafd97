//! Memory: the heap of one instance of each FMU, and the size of each .fmu file.
//!
//! A counting `#[global_allocator]` measures, for Puma560 and Aftc:
//! - the model description, built once per process and shared by all instances;
//! - one instance: fmi2Instantiate, fmi2SetupExperiment, fmi2EnterInitializationMode
//!   and fmi2ExitInitializationMode (bytes allocated in total, and still live after
//!   them: the instance's heap);
//! - 1000 steps (fmi2GetReal of every output, fmi2DoStep): no allocation;
//! - fmi2GetFMUstate, and what fmi2FreeFMUstate with fmi2FreeInstance give back.
//!
//! The models run in this process through the same generic C entry points their
//! FMUs' binaries export (`conformance::inprocess`), since a dlopened binary allocates
//! through its own allocator, which this counter cannot see.
//!
//! ```text
//! cargo bench -p study --bench memory
//! ```

mod common;

use conformance::inprocess::{functions, Exported};
use fmi2_export::ffi::{Fmi2CallbackFunctions, Fmi2Status};
use fmu_models::{AftcFmu, Puma560Fmu};
use std::alloc::{GlobalAlloc, Layout, System};
use std::ffi::{c_void, CString};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
static ALLOCATED: AtomicUsize = AtomicUsize::new(0);
static LIVE: AtomicUsize = AtomicUsize::new(0);

// SAFETY: forwards to the system allocator and only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Relaxed);
        ALLOCATED.fetch_add(layout.size(), Relaxed);
        LIVE.fetch_add(layout.size(), Relaxed);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Relaxed);
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Relaxed);
        ALLOCATED.fetch_add(new_size, Relaxed);
        LIVE.fetch_add(new_size, Relaxed);
        LIVE.fetch_sub(layout.size(), Relaxed);
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations, bytes allocated and the change of the live bytes over `f`.
#[derive(Clone, Copy, Debug)]
struct Heap {
    allocations: usize,
    allocated: usize,
    live: isize,
}

fn measure<T>(f: impl FnOnce() -> T) -> (T, Heap) {
    let (n0, a0, l0) = (
        ALLOCATIONS.load(Relaxed),
        ALLOCATED.load(Relaxed),
        LIVE.load(Relaxed),
    );
    let r = f();
    let heap = Heap {
        allocations: ALLOCATIONS.load(Relaxed) - n0,
        allocated: ALLOCATED.load(Relaxed) - a0,
        live: LIVE.load(Relaxed) as isize - l0 as isize,
    };
    (r, heap)
}

fn ok(s: Fmi2Status) {
    assert_eq!(s, Fmi2Status::Ok);
}

struct Row {
    model: &'static str,
    description: Heap,
    instance: Heap,
    steps: Heap,
    state: Heap,
    free: Heap,
}

/// Instantiates and initializes one `M` through the C ABI, steps it 1000 times with
/// its inputs at their start values, takes an FMU state and frees everything.
fn instance_heap<M: Exported>(model: &'static str) -> Row {
    let ((), description) = measure(|| {
        M::description();
    });
    let f = functions::<M>();
    let callbacks = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: std::ptr::null_mut(),
    };
    let name = CString::new(model).unwrap();
    let guid = CString::new(M::description().guid.as_str()).unwrap();
    // SAFETY (all calls below): FMI 2.0 calls on a live instance.
    let (c, instance) = measure(|| unsafe {
        let c = (f.fmi2Instantiate)(
            name.as_ptr(),
            1,
            guid.as_ptr(),
            std::ptr::null(),
            &callbacks,
            0,
            0,
        );
        assert!(!c.is_null());
        ok((f.fmi2SetupExperiment)(c, 0, 0.0, 0.0, 0, 0.0));
        ok((f.fmi2EnterInitializationMode)(c));
        ok((f.fmi2ExitInitializationMode)(c));
        c
    });
    let outputs: Vec<u32> = M::description()
        .outputs()
        .filter(|(_, v)| v.store() == fmi2_export::Store::Real)
        .map(|(_, v)| v.value_reference)
        .collect();
    let mut y = vec![0.0; outputs.len()];
    let ((), steps) = measure(|| unsafe {
        for k in 0..1000 {
            ok((f.fmi2GetReal)(
                c,
                outputs.as_ptr(),
                outputs.len(),
                y.as_mut_ptr(),
            ));
            ok((f.fmi2DoStep)(c, k as f64 * 1e-3, 1e-3, 1));
        }
    });
    let mut s: *mut c_void = std::ptr::null_mut();
    let ((), state) = measure(|| unsafe { ok((f.fmi2GetFMUstate)(c, &mut s)) });
    let ((), free) = measure(|| unsafe {
        ok((f.fmi2FreeFMUstate)(c, &mut s));
        (f.fmi2FreeInstance)(c);
    });
    Row {
        model,
        description,
        instance,
        steps,
        state,
        free,
    }
}

fn kib(bytes: impl Into<f64>) -> String {
    format!("{:.1} KiB", bytes.into() / 1024.0)
}

fn file_size(path: &std::path::Path) -> String {
    std::fs::metadata(path)
        .map(|m| kib(m.len() as f64))
        .unwrap_or_else(|_| "(not built)".into())
}

fn main() {
    println!("{}", common::machine());
    let rows = [
        instance_heap::<Puma560Fmu>("Puma560"),
        instance_heap::<AftcFmu>("Aftc"),
    ];
    println!(
        "{:<8} {:>20} {:>24} {:>14} {:>11} {:>16} {:>12}",
        "model",
        "description (once)",
        "instantiate+initialize",
        "instance live",
        "1000 steps",
        "fmi2GetFMUstate",
        "freed"
    );
    for r in &rows {
        println!(
            "{:<8} {:>20} {:>24} {:>14} {:>11} {:>16} {:>12}",
            r.model,
            format!(
                "{} ({} al.)",
                kib(r.description.live as f64),
                r.description.allocations
            ),
            format!(
                "{} ({} al.)",
                kib(r.instance.allocated as f64),
                r.instance.allocations
            ),
            kib(r.instance.live as f64),
            format!("{} al.", r.steps.allocations),
            format!(
                "{} ({} al.)",
                kib(r.state.allocated as f64),
                r.state.allocations
            ),
            kib(-r.free.live as f64),
        );
    }
    println!(
        "\nsizes of the packaged FMUs (cargo run --release -p fmu-build; --bin package-fixtures):"
    );
    let fmu = fmu_build::fmu_dir();
    for spec in fmu_build::ALL {
        let id = spec.model_identifier();
        println!(
            "  {id}.fmu {:>10}   binary {:>10}",
            file_size(&fmu.join(format!("{id}.fmu"))),
            file_size(&fmu_build::library_path(&spec))
        );
    }
    for spec in fmu_build::fixtures::ALL {
        println!(
            "  fixtures/{}.fmu {:>10}",
            spec.model_identifier(),
            file_size(&fmu_build::fixtures::fixture_path(&spec))
        );
    }
    for r in &rows {
        assert_eq!(r.steps.allocations, 0, "{}: steps allocated", r.model);
    }
}
