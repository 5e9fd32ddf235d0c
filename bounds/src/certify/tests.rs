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
