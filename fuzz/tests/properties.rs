//! proptest over 𝒟: claims the engine reports as holding are also checked by proptest, and a
//! weakened claim must fail with a shrunk case close to the origin.

use fuzz::point::Point;
use fuzz::strategy::region_states;
use fuzz::{Setup, claim};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestError, TestRunner};

fn holds(id: &str, weakened: bool, x: &fuzz::ErrorState, setup: &Setup) -> bool {
    let p = Point::new(setup, x);
    !claim(id).unwrap().evaluate(setup, &p, weakened).violated()
}

/// The steps of a claim's proof chain at x that fail, by name.
fn failing_steps(
    id: &str,
    x: &fuzz::ErrorState,
    setup: &Setup,
    only_eq: bool,
) -> Vec<&'static str> {
    let p = Point::new(setup, x);
    let v = claim(id).unwrap().evaluate(setup, &p, false);
    v.steps
        .iter()
        .filter(|s| !only_eq || s.relation == fuzz::Relation::Eq)
        .filter(|s| s.violated())
        .map(|s| s.name)
        .collect()
}

proptest! {
    #![proptest_config(Config { cases: 200, failure_persistence: None, ..Config::default() })]

    /// (6.21), (6.22): the expansions of V̇1 and V̇2 from the vectors equal the exact rates (identities),
    /// and every step of the (6.28) chain — (6.23)–(6.26), the spurious and X terms, the display before
    /// (6.28) — holds on 𝒟.
    #[test]
    fn the_rate_chains_hold_on_d(x in region_states(&Setup::thesis().unwrap())) {
        let setup = Setup::thesis().unwrap();
        let f = failing_steps("(6.28)", &x, &setup, false);
        prop_assert!(f.is_empty(), "(6.28) chain at {x:?}: {f:?}");
        let f = failing_steps("(6.37)", &x, &setup, true);
        prop_assert!(f.is_empty(), "(6.37) identities at {x:?}: {f:?}");
    }

    #[test]
    fn attitude_and_norm_bounds_hold_on_d(x in region_states(&Setup::thesis().unwrap())) {
        let setup = Setup::thesis().unwrap();
        for id in ["(C.4)", "(6.24)", "(6.52)", "(6.53)", "(6.57)", "(6.28)"] {
            prop_assert!(holds(id, false, &x, &setup), "{id} at {x:?}");
        }
    }
}

/// The weakened (6.49) (‖e_R‖² ≤ Ψ) fails; proptest's shrinking must bring the case toward the
/// origin (every block shrinks toward zero) while keeping it in 𝒟.
#[test]
fn shrinking_moves_a_weakened_counterexample_toward_the_origin() {
    let setup = Setup::thesis().unwrap();
    let mut runner = TestRunner::new(Config {
        cases: 200,
        failure_persistence: None,
        ..Config::default()
    });
    let result = runner.run(&region_states(&setup), |x| {
        prop_assert!(holds("(6.49)", true, &x, &setup));
        Ok(())
    });
    match result {
        Err(TestError::Fail(_, x)) => {
            assert!(fuzz::Domain::Region.contains(&setup, &x));
            let small = |a: [f64; 3]| a.iter().all(|c| c.abs() < 1e-6);
            // The violation needs only an attitude error: the other blocks shrink to zero.
            assert!(small(x.e_p) && small(x.v) && small(x.omega), "{x:?}");
            assert!(x.angle() > 0.0);
        }
        other => panic!("the weakened (6.49) must fail: {other:?}"),
    }
}
