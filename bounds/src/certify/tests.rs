use super::*;

#[test]
fn thesis_les_is_certified() {
    let c = HoverController::thesis();
    let chart = ChartLoop::new(&c, &Reference::hover_at(Vector3::zeros()));
    let les = certify_les(&chart, &Mat::identity(), 0.0).expect("LES certificate");
    assert!(les.margin > 0.0);
    // The Jacobian is enclosed over the Krawczyk box X* of the exact equilibrium: it holds the
    // Jacobian at the box's centre, and X* is tiny, so the enclosure is thin (rounding and δ only).
    assert!(les.equilibrium.test.contained && les.equilibrium.test.radius < 1e-11);
    let centre: [inari::Interval; 12] =
        std::array::from_fn(|i| model::interval::point(les.equilibrium.test.centre[i]));
    let (_, at_centre) = chart.jacobian_enclosure(&centre).unwrap();
    let mut width = 0.0f64;
    for i in 0..12 {
        for j in 0..12 {
            assert!(at_centre[i][j].subset(les.jacobian[i][j]), "({i}, {j})");
            width = width.max(les.jacobian[i][j].wid());
        }
    }
    eprintln!("largest entry width of the Jacobian over X*: {width:.2e}");
    assert!(width < 1e-6, "{width}");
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

/// The audit's budget (Q searched) closes a far larger level than the small one (Q = I) — the reason
/// the audit uses it.
#[test]
fn the_audit_budget_certifies_a_larger_region_than_q_identity() {
    let t = std::time::Instant::now();
    let run = |o: &CertifyOptions| {
        certify(&Platform::thesis_quadrotor(), &Gains::THESIS, o, &|_| {})
            .expect("a certified region")
            .summary
    };
    let audit = run(&CertifyOptions::audit());
    let small = run(&CertifyOptions::small());
    eprintln!("audit {:?}\nsmall {:?}\nin {:?}", audit, small, t.elapsed());
    assert!(audit.c > 10.0 * small.c, "{} vs {}", audit.c, small.c);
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
    // The decay rate claimed is the λ fraction of the linear rate 2α + λ_min(Q)/λ_max(P) of the
    // shifted Lyapunov equation (Q = I here), as the fixture computes it.
    let (_, _, lambda) = crate::certify::test_support::thesis_setup([1.0; 4]);
    assert!(
        (r.summary.lambda - lambda).abs() <= 1e-12 * lambda,
        "{} vs {lambda}",
        r.summary.lambda
    );
    // The leaves tile the root cube: every point of it lies in exactly one leaf box (a wrong child
    // path would leave holes or overlaps — a region that proves nothing about the holes).
    let root = r.region.root_half_width;
    let boxes: Vec<_> = r
        .region
        .leaves
        .iter()
        .map(|l| region::box_of(root, &l.path))
        .collect();
    assert!(boxes.len() > 1, "the search split at least once");
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(7);
    for _ in 0..2000 {
        let y: [f64; 12] = std::array::from_fn(|_| rand::Rng::random_range(&mut rng, -root..root));
        let inside = boxes
            .iter()
            .filter(|b| (0..12).all(|i| b[i].inf() <= y[i] && y[i] < b[i].sup()))
            .count();
        assert_eq!(inside, 1, "{y:?} lies in {inside} leaves");
    }
}

#[test]
fn slowest_rate_is_minus_the_largest_real_part_of_the_spectrum() {
    // A block-diagonal A with eigenvalues −2 ± 5i, −3, −4, …: the slowest rate is 2.
    let mut a = Mat::zeros();
    a[(0, 0)] = -2.0;
    a[(1, 1)] = -2.0;
    a[(0, 1)] = 5.0;
    a[(1, 0)] = -5.0;
    for i in 2..12 {
        a[(i, i)] = -(i as f64 + 1.0);
    }
    assert!((lyapunov::slowest_rate(&a) - 2.0).abs() < 1e-9);
    // Negative control: one unstable mode (+0.5) makes the rate −0.5.
    a[(7, 7)] = 0.5;
    assert!((lyapunov::slowest_rate(&a) + 0.5).abs() < 1e-9);
}

#[test]
fn slice_extent_is_the_reach_of_the_level_set_along_its_softest_direction() {
    // P with a rotated 3-block B (eigenvalues 4, 9, 16) at k = 3: {x_b : x_bᵀ B x_b ≤ c} reaches
    // √(c / 4) along B's softest eigenvector, and no direction reaches farther.
    let r = nalgebra::Rotation3::from_euler_angles(0.3, -0.7, 1.1).into_inner();
    let b = r * Matrix3::from_diagonal(&Vector3::new(4.0, 9.0, 16.0)) * r.transpose();
    let mut p = Mat::identity();
    for i in 0..3 {
        for j in 0..3 {
            p[(3 + i, 3 + j)] = b[(i, j)];
        }
    }
    let c = 2.0;
    let e = slice_extent(&p, 3, c);
    assert!((e - (c / 4.0f64).sqrt()).abs() < 1e-12, "{e}");
    let soft = r * Vector3::x() * e;
    assert!((soft.dot(&(b * soft)) - c).abs() < 1e-12);
    for k in 0..50 {
        let t = k as f64 * 0.37;
        let u = Vector3::new(t.cos(), t.sin() * (2.0 * t).cos(), (2.0 * t).sin()).normalize() * e;
        assert!(u.dot(&(b * u)) >= c * (1.0 - 1e-12), "direction {k}");
    }
}

#[test]
fn the_sampled_level_is_at_least_the_certified_one_and_seeded() {
    let r = certify(
        &Platform::thesis_quadrotor(),
        &Gains::THESIS,
        &CertifyOptions::small(),
        &|_| {},
    )
    .expect("certified");
    let controller = HoverController::thesis();
    let chart = ChartLoop::new(&controller, &Reference::hover_at(Vector3::zeros()));
    let w = Whitened {
        chart: &chart,
        lt: r.les.l.transpose(),
    };
    let o = sampling::SamplingOptions {
        samples: 5000,
        seed: 3,
        bisection_steps: 4,
    };
    let s1 = sampling::sampled_level(&w, r.summary.c, &o);
    assert!(s1.c >= r.summary.c && s1.c_violated > s1.c, "{s1:?}");
    assert!(sampling::violated(&w, s1.c_violated, &o));
    assert_eq!(s1, sampling::sampled_level(&w, r.summary.c, &o));
    // Negative control: the sampler does see V̇ ≥ 0 far out.
    assert!(sampling::violated(&w, 1e6, &o));
    // From a violated start the level descends (by factors of 4, then bisection) to one the samples
    // do not refute, with a refuted one above it.
    let far = sampling::sampled_level(&w, 1e6, &o);
    assert!(far.c < 1e6 && far.c_violated > far.c, "{far:?}");
    assert!(!sampling::violated(&w, far.c, &o) && sampling::violated(&w, far.c_violated, &o));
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

/// The same certificate bytes and the same sampled level whatever the number of threads.
#[test]
fn the_certificate_does_not_depend_on_the_thread_count() {
    let mut o = CertifyOptions::small();
    o.region.max_boxes = 48;
    o.region.bisection_steps = 1;
    o.sampling = Some(sampling::SamplingOptions {
        samples: 3 * sampling::CHUNK + 17,
        seed: 5,
        bisection_steps: 2,
    });
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| {
                let r = certify(&Platform::thesis_quadrotor(), &Gains::THESIS, &o, &|_| {})
                    .expect("certified");
                // The reported ratio is the certified level over the sampled one.
                let sampled = r.summary.sampled.as_ref().expect("sampled");
                assert_eq!(r.summary.ratio, Some(r.summary.c / sampled.c));
                (r.certificate.to_json(), r.summary.sampled)
            })
    };
    let (one, s1) = run(1);
    let (three, s3) = run(3);
    // The seal is a hash of the content: 16 hex digits, reproduced by compute_hash, and moved by
    // any change of the content (here one character of the claim).
    let cert: Certificate = serde_json::from_str(&one).expect("a certificate");
    assert!(
        cert.content_hash.len() == 16 && cert.content_hash.chars().all(|c| c.is_ascii_hexdigit())
    );
    assert_eq!(cert.compute_hash(), cert.content_hash);
    let mut tampered = cert.clone();
    tampered.claim.push(' ');
    assert_ne!(tampered.compute_hash(), cert.content_hash);
    let json: serde_json::Value = serde_json::from_str(&one).expect("the certificate is JSON");
    assert_eq!(json["format"], FORMAT);
    assert!(json["boxes"].as_array().is_some_and(|b| !b.is_empty()));
    assert_eq!(s1, s3);
    assert!(
        one == three,
        "the certificate differs between 1 and 3 threads"
    );
}

/// `CertifyOptions::audit` is [`CertifyOptions::small`] with Q searched, nothing else (its doc, and
/// what keeps the audit's certify step at about a second: the default budget is 60× larger and
/// samples a level besides).
#[test]
fn the_audit_options_are_the_small_budget_with_q_searched() {
    let (audit, small) = (CertifyOptions::audit(), CertifyOptions::small());
    assert!(audit.search_q && !small.search_q);
    assert_eq!(audit.region, small.region);
    assert_eq!(audit.region.max_boxes, 64);
    assert!(audit.sampling.is_none());
    assert_eq!(audit.q_diagonal, small.q_diagonal);
    assert_eq!(
        (audit.lambda_fraction, audit.shift_fraction),
        (small.lambda_fraction, small.shift_fraction)
    );
}
