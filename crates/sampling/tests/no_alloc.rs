//! `start_sample`, `get_1d`, `get_2d` and `camera_sample` never allocate
//! (checked with a counting global allocator that counts the allocations of
//! each thread apart: the test harness's own threads may allocate meanwhile,
//! and once did, in CI).

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    /// Allocations made by this thread (a const-initialised thread local:
    /// reading it allocates nothing).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// Allocations made so far by the calling thread.
fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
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
    let before = allocations();
    let v: Vec<u64> = Vec::with_capacity(std::hint::black_box(10));
    assert!(allocations() > before && v.capacity() >= 10);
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
        let before = allocations();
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
        let after = allocations();
        assert_eq!(
            after,
            before,
            "{lbl}: {} allocations (acc {acc})",
            after - before
        );
    }
}
