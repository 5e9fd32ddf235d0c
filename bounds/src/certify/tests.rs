use super::*;

#[test]
fn thesis_les_is_certified() {
    let c = HoverController::thesis();
    let chart = ChartLoop::new(&c, &Reference::hover_at(Vector3::zeros()));
    let les = certify_les(&chart, &Mat::identity(), 0.0).expect("LES certificate");
    assert!(les.margin > 0.0);
}

#[test]
fn an_unstable_gain_set_gets_no_les_certificate() {
    // Negative control: k_ω < 0 makes the attitude loop unstable.
    let g = Gains {
        kw: -0.7,
        ..Gains::THESIS
    };
    let r = certify(
        &Platform::thesis_quadrotor(),
        &g,
        &CertifyOptions::small(),
        &|_| {},
    );
    assert!(matches!(r, Err(CertifyFailure::Les(_))), "{r:?}");
}

#[test]
fn small_budget_certifies_a_region_for_the_thesis() {
    // Also the audit summary path.
    let t = std::time::Instant::now();
    let r = certify(
        &Platform::thesis_quadrotor(),
        &Gains::THESIS,
        &CertifyOptions::small(),
        &|_| {},
    )
    .expect("a certified region");
    eprintln!("{:?} in {:?}", r.summary, t.elapsed());
    assert!(r.summary.c > 0.0 && r.summary.attitude_error_deg > 0.0);
}

/// The numbers of issue 14 (run with `--ignored --nocapture`): the default budget, the sampled level
/// with 10⁶ samples, the ratio.
#[test]
#[ignore]
fn issue_14_numbers_for_the_thesis() {
    let t = std::time::Instant::now();
    let r = certify(
        &Platform::thesis_quadrotor(),
        &Gains::THESIS,
        &CertifyOptions::default(),
        &|_| {},
    )
    .expect("a certified region");
    let el = t.elapsed();
    eprintln!("certify: {:?} in {:?}", r.summary, el);
    let controller = HoverController::thesis();
    let chart = ChartLoop::new(&controller, &Reference::hover_at(Vector3::zeros()));
    let w = Whitened {
        chart: &chart,
        lt: r.les.l.transpose(),
    };
    let t = std::time::Instant::now();
    let n = std::env::var("HOVERPROOF_SAMPLES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let cs = sampling::sampled_level(&w, 100.0 * r.summary.c, n, 1);
    eprintln!(
        "sampled level ({n} samples of a ball of 100 c): {cs:e} in {:?}; ratio certified/sampled = {:.3}",
        t.elapsed(),
        r.summary.c / cs
    );
}

/// Independent of the proof: trajectories of the f64 closed loop (RK4 in the chart) from random points
/// of the certified set converge and V decreases along them at about the certified rate.
#[test]
fn trajectories_from_the_certified_set_converge_with_v_decreasing() {
    use rand::{Rng, SeedableRng};
    let r = certify(
        &Platform::thesis_quadrotor(),
        &Gains::THESIS,
        &CertifyOptions::small(),
        &|_| {},
    )
    .expect("certified");
    let controller = HoverController::thesis();
    let chart = ChartLoop::new(&controller, &Reference::hover_at(Vector3::zeros()));
    let lt = r.les.l.transpose();
    let v = |x: &nalgebra::SVector<f64, 12>| (lt * x).norm_squared();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    for _ in 0..20 {
        let y = nalgebra::SVector::<f64, 12>::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let y = y.normalize() * r.summary.c.sqrt() * rng.random_range(0.5..1.0);
        let mut x = whitened::x_of_y(&lt, &y);
        let v0 = v(&x);
        let h = 0.01;
        let mut prev = v0;
        for step in 0..3000 {
            let k1 = chart.field(&x);
            let k2 = chart.field(&(x + k1 * (h / 2.0)));
            let k3 = chart.field(&(x + k2 * (h / 2.0)));
            let k4 = chart.field(&(x + k3 * h));
            x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
            let now = v(&x);
            assert!(
                now <= prev * (1.0 + 1e-9) + 1e-30,
                "V rose at step {step}: {prev:e} → {now:e}"
            );
            prev = now;
        }
        // 30 s at rate λ: V(30) ≤ V(0) e^{−30 λ} (up to integration error).
        assert!(
            prev <= v0 * (-30.0 * r.summary.lambda).exp() * 1.01 + 1e-30,
            "{prev:e} vs {v0:e}"
        );
    }
}
