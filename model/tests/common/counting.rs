//! A counting global allocator for the no-allocation tests: it counts the allocations of the thread
//! that asks ([`count`]), not of the whole process, so the test harness's own threads (which may
//! allocate while a test runs, e.g. under load) cannot make a hot path look as if it allocated.
//! Install it in a test crate with `#[global_allocator] static GLOBAL: Counting = Counting;`.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    // `const` and a `Cell<usize>` (no destructor): reading it never allocates, so the allocator
    // may touch it.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

/// The system allocator, counting each thread's allocations.
pub struct Counting;

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// The allocations this thread has made so far.
pub fn count() -> usize {
    ALLOCATIONS.with(Cell::get)
}
