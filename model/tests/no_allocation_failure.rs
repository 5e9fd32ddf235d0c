//! A run with a rotor failure and a reconfiguration allocates nothing per step: a counting global
//! allocator sees the same number of allocations for a 1 s and a 3 s run (the fixed set-up and summary
//! allocations only). Its own test binary, with one test, so no other thread allocates meanwhile.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use model::simulation::failure::{FailureSpec, ReconfigurationStatus};
use model::simulation::{Scenario, Simulator};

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
fn a_failure_run_allocates_nothing_per_step() {
    let count = |duration: f64| {
        let mut sc = Scenario::hover(duration);
        sc.platform = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../examples/platforms/y_hexarotor.toml"
        )
        .into();
        let sim = Simulator::new(&sc)
            .unwrap()
            .with_failure(FailureSpec {
                rotor: 3,
                time: 0.2,
                reconfigure_delay: Some(0.05),
            })
            .unwrap();
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        let summary = sim.run_from(&sim.initial, |_| {});
        let after = ALLOCATIONS.load(Ordering::SeqCst);
        let f = summary.failure.as_ref().unwrap();
        assert_eq!(f.reconfiguration.status, ReconfigurationStatus::Applied);
        drop(summary);
        after - before
    };
    let (short, long) = (count(1.0), count(3.0));
    assert_eq!(
        short,
        long,
        "1000 more steps allocated {} times",
        long - short
    );
    assert!(
        short > 0,
        "negative control: the set-up and the summary do allocate"
    );
}
