//! `start_sample`, `get_1d`, `get_2d` and `camera_sample` never allocate
//! (checked with a counting global allocator; a single test in this binary,
//! so no other test thread allocates meanwhile).

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn hot_calls_do_not_allocate() {
    // The counter sees allocations (so the test can fail).
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let v: Vec<u64> = Vec::with_capacity(std::hint::black_box(10));
    assert!(ALLOCATIONS.load(Ordering::SeqCst) > before && v.capacity() >= 10);
    for (name, params) in common::configurations() {
        let lbl = common::label(name, &params);
        let mut s = common::make(name, &params, 16, [32, 32], 1);
        let a1 = s.request_1d_array(8);
        let a2 = s.request_2d_array(16);
        // Warm up lazily built tables and the pixel buffers.
        for p in 0..4 {
            s.start_pixel([p, p]);
            s.start_sample(0);
            s.camera_sample();
            s.get_1d();
        }
        s.start_pixel([5, 6]);
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        let mut acc = 0.0f32;
        for i in 0..s.pixel_sample_count() {
            s.start_sample(i);
            let cs = s.camera_sample();
            acc += cs.film[0] + cs.time;
            acc += s.array_1d(a1)[0] + s.array_2d(a2)[3][1];
            for _ in 0..40 {
                acc += s.get_1d();
                acc += s.get_2d()[1];
            }
        }
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        assert_eq!(
            after,
            before,
            "{lbl}: {} allocations (acc {acc})",
            after - before
        );
    }
}
