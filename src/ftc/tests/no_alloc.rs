//! `Controller::update` does not touch the heap (static nalgebra types only).

use ftc::*;

mod support;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ALLOCS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: the thread-local may be gone during thread teardown.
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCS.try_with(|c| c.set(c.get() + 1));
        System.realloc(ptr, layout, new_size)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCS.with(|c| c.get())
}

#[test]
fn update_does_not_allocate() {
    // The counter works: a heap allocation on this thread is seen.
    let n0 = allocations();
    std::hint::black_box(vec![1u8; 16]);
    assert!(allocations() > n0);
    let model = |q: &Vec3, qd: &Vec3| {
        let c = q[1].cos();
        (
            Mat3::new(3.0 + c, 0.5 * c, 0.0, 0.5 * c, 2.0, 0.1, 0.0, 0.1, 1.0),
            Vec3::new(qd[0] * qd[1], 9.8 * c, 0.0),
        )
    };
    let velocities = [
        VelocitySource::Measured,
        VelocitySource::BackwardDifference,
        VelocitySource::Soed(Soed::levant(6.0)),
    ];
    let reachings = [
        ReachingLaw::SuperTwisting { k1: 5.0, k2: 6.0 },
        ReachingLaw::Sigmoid {
            gain: 6.0,
            b: 1000.0,
        },
        ReachingLaw::Continuous {
            k1: 7.0,
            k2: 7.0,
            nu: 0.5,
        },
        ReachingLaw::Sign { gain: 1.0 },
    ];
    let detections = [
        Detection::Torque([1.0; 3]),
        Detection::Adaptive {
            torque: [1.0; 3],
            widening: 1.0,
            filter_time: 0.05,
        },
    ];
    for (velocity, detection) in velocities
        .into_iter()
        .flat_map(|v| detections.map(|d| (v, d)))
    {
        for reaching in reachings {
            for law in [Law::Aftc, Law::Pftc, Law::Ctc { kp: 15.0, kv: 10.0 }] {
                let ctl = Controller::new(ControllerConfig {
                    law,
                    surface: Surface::SECTION_V,
                    reaching,
                    velocity,
                    filter_time: 0.01,
                    detection,
                    detection_hysteresis: 0.0,
                    // Quantized angles (crate::QuantizedTde) for two of the laws.
                    q_resolution: if law == Law::Pftc { 0.0 } else { 1e-4 },
                })
                .unwrap();
                let before = allocations();
                let mut st = ControllerState::new();
                let mut q = Vec3::zeros();
                for k in 0..100 {
                    let t = k as f64 * 1e-3;
                    let r = paper_reference(std::f64::consts::PI / 5.0, t);
                    let (o, s2) = ctl
                        .update(
                            &model,
                            &st,
                            &Measurement { q, qd: r.qd },
                            &r,
                            [1e-3, 1.1e-3][k % 2],
                        )
                        .unwrap();
                    st = s2;
                    q = r.q + Vec3::repeat(1e-4 * (t * 50.0).sin());
                    std::hint::black_box(o);
                }
                assert_eq!(allocations(), before, "{law:?} {reaching:?} {velocity:?}");
            }
        }
    }
}
