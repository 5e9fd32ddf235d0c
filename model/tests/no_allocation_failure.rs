//! A run with a rotor failure and a reconfiguration allocates nothing per step: a counting global
//! allocator sees the same number of allocations for a 1 s and a 3 s run (the fixed set-up and summary
//! allocations only). The counter is per thread (`common/counting.rs`): the harness's threads are not counted.

use model::simulation::failure::{FailureSpec, ReconfigurationStatus};
use model::simulation::{Scenario, Simulator};

#[path = "common/counting.rs"]
mod counting;
use counting::{Counting, count};

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn a_failure_run_allocates_nothing_per_step() {
    let allocations = |duration: f64| {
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
        let before = count();
        let summary = sim.run_from(&sim.initial, |_| {});
        let after = count();
        let f = summary.failure.as_ref().unwrap();
        assert_eq!(f.reconfiguration.status, ReconfigurationStatus::Applied);
        drop(summary);
        after - before
    };
    let (short, long) = (allocations(1.0), allocations(3.0));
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
