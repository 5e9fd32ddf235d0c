use super::*;

#[test]
fn the_rigorous_jacobian_encloses_the_f64_one_in_the_same_chart() {
    let c = HoverController::thesis();
    let (lmi, _) = HoverLmi::new(&c);
    let enc = rigorous_jacobian(&c).expect("interval closed loop at hover");
    assert!(lmi.with_jacobian_enclosure(enc.clone()).is_some());
    // Negative control: without the chart similarity the enclosure is refused.
    let reference = Reference::hover_at(Vector3::zeros());
    let raw = model::chart::ChartLoop::new(&c, &reference)
        .jacobian_at_hover()
        .unwrap();
    let unmapped = IMat::from_fn(12, |i, j| raw[i][j]);
    let (lmi, _) = HoverLmi::new(&c);
    assert!(lmi.with_jacobian_enclosure(unmapped).is_none());
}

/// The rigorous Hessians are accepted; negative control: the same derivation without the
/// coupling through R_d (D = [0, 0, I, 0], i.e. G = 0) is refused, as is a k_R off by 1 %.
#[test]
fn the_rigorous_hessians_are_accepted_and_a_wrong_derivation_is_refused() {
    let c = HoverController::thesis();
    let reference = Reference::hover_at(Vector3::zeros());
    let r_eq = linearize(&c, &reference).equilibrium_attitude;
    let enc = rigorous_piece_hessians(&c, &reference, &r_eq).unwrap();
    let (lmi, _) = HoverLmi::new(&c);
    assert!(lmi.with_hessian_enclosures(enc.h.clone()).is_some());
    let mut no_coupling = enc.h.clone();
    no_coupling[2] = IMat::from_fn(12, |i, j| {
        let kr = Gains::THESIS.kr;
        match (i, j) {
            (6..=8, 6..=8) if i == j => point(kr),
            (9.., 9..) => {
                point(0.5)
                    * (point(c.plant.inertia[(i - 9, j - 9)])
                        + point(c.plant.inertia[(j - 9, i - 9)]))
            }
            _ => point(0.0),
        }
    });
    let (lmi, _) = HoverLmi::new(&c);
    assert!(lmi.with_hessian_enclosures(no_coupling).is_none());
    let mut scaled = enc.h.clone();
    scaled[2] = scaled[2].scale(point(1.01));
    let (lmi, _) = HoverLmi::new(&c);
    assert!(lmi.with_hessian_enclosures(scaled).is_none());
    let v = thesis_v_near_hover(
        &Platform::thesis_quadrotor(),
        &Gains::THESIS,
        &AnalysisParams::thesis_reproduction(),
    )
    .unwrap();
    assert!(!v.enclosure.contains("PENDING"), "{}", v.enclosure);
}

fn thesis() -> (HoverLmi, AdmissibleBox) {
    let an = Analysis::new(
        PlantConstants::from_platform(&Platform::thesis_quadrotor()).unwrap(),
        Gains::THESIS,
        AnalysisParams::thesis_reproduction(),
    );
    let (lmi, _) = HoverLmi::new(&HoverController::thesis());
    (lmi, admissible_box(&an, KAPPA_RANGE))
}

/// The thesis answer: some weight κ works, κ = 1 does not — both certified.
#[test]
fn thesis_v_decreases_near_hover_only_with_a_weight() {
    let v = thesis_v_near_hover(
        &Platform::thesis_quadrotor(),
        &Gains::THESIS,
        &AnalysisParams::thesis_reproduction(),
    )
    .unwrap();
    let LmiVerdict::Feasible(f) = &v.free_kappa else {
        panic!("{:?}", v.free_kappa)
    };
    assert!(f.kappa > 1.0 && f.p_pivot > 0.0 && f.vdot_pivot > 0.0);
    assert!(f.c1 > v.admissible.c1.0 && f.c1 < v.admissible.c1.1);
    assert!(f.c2 > v.admissible.c2.0 && f.c2 < v.admissible.c2.1);
    assert!(v.kappa_one.is_infeasible(), "{:?}", v.kappa_one);
    assert!(v.spectral_abscissa < 0.0);
    // Both rest on the enclosures over the Krawczyk box of the exact equilibrium, and every
    // negative control run on those enclosures was rejected.
    let eq = v.equilibrium.as_ref().expect("equilibrium box");
    assert!(eq.krawczyk.test.contained && eq.krawczyk.test.radius < 1e-12);
    assert!(eq.a_width < 1e-6 && eq.h_width < 1e-6, "{eq:?}");
    assert!(v.enclosure.starts_with("at the exact equilibrium"));
    let c = v.controls.expect("controls");
    assert!(c.all_rejected(), "{c:?}");
    assert_eq!(c.witness_at_kappa_one_rejected, Some(true));
    assert_eq!(c.farkas_widened_rejected, Some(true));
    // The witness is inside (6.8)–(6.10) by interval evaluation, and κ = 1 was refuted on a box
    // containing the f64 admissible box.
    assert_eq!(v.witness_admissible, Some(true));
    let (_, f64_box) = thesis();
    // Both boxes are the outer box of the enclosure itself (not the f64 box, which it contains
    // strictly: the f64 ends carry no rounding guarantee).
    let e = v
        .admissible_enclosure
        .as_ref()
        .expect("(6.8)–(6.10) enclosed");
    let (c1, c2) = e.outer();
    assert!(c1.1 > f64_box.c1.1 && c2.0 < f64_box.c2.0 && c2.1 > f64_box.c2.1);
    for b in [v.kappa_one_box, v.admissible] {
        assert_eq!((b.c1, b.c2), (c1, c2));
    }
    for b in [v.kappa_one_box, v.admissible] {
        assert!(b.c1.0 == 0.0 && b.c1.1 >= f64_box.c1.1);
        assert!(b.c2.0 <= f64_box.c2.0 && b.c2.1 >= f64_box.c2.1);
        assert!(b.c2.1 - b.c2.0 < f64_box.c2.1 - f64_box.c2.0 + 1e-12);
    }
}

/// The box enclosures are refused when they do not belong to the LMI's chart: the Jacobian over
/// the Krawczyk box mapped to the exponential chart (factor 2 on the η rows/columns), and H2
/// scaled by 1.01.
#[test]
fn box_enclosures_in_a_wrong_chart_are_refused() {
    let c = HoverController::thesis();
    let (lmi, eq, chart) = equilibrium_lmi(&c).expect("equilibrium LMI");
    let x = eq.krawczyk.intervals();
    let (_, a) = chart.jacobian_enclosure(&x).unwrap();
    let reference = Reference::hover_at(Vector3::zeros());
    let hb = piece_hessians_over_box(&c, &reference, &chart.r_eq, &x).unwrap();
    let t = |i: usize| if (6..9).contains(&i) { 2.0 } else { 1.0 };
    let fresh = || HoverLmi::new(&c).0.in_cayley_chart();
    let a_enc = IMat::from_fn(12, |i, j| a[i][j]);
    assert!(
        fresh()
            .with_box_enclosures(a_enc.clone(), hb.h.clone())
            .is_some()
    );
    let exp_chart = IMat::from_fn(12, |i, j| a[i][j] * point(t(i) / t(j)));
    assert!(
        fresh()
            .with_box_enclosures(exp_chart, hb.h.clone())
            .is_none()
    );
    let mut scaled = hb.h.clone();
    scaled[2] = scaled[2].scale(point(1.01));
    assert!(fresh().with_box_enclosures(a_enc, scaled).is_none());
    // The LMI built from them certifies the κ-free witness and refutes κ = 1.
    assert!(lmi.a_enc.at(0, 3).contains(1.0));
}

/// Negative controls: the κ = 1 certificate is rejected once tampered (a weight made negative,
/// a direction replaced, the box widened to include the feasible κ); the feasible point does
/// not certify at κ = 1; an unstable gain set certifies no point.
#[test]
fn certificates_reject_tampering_and_wrong_points() {
    let (lmi, b) = thesis();
    let one = AdmissibleBox {
        kappa: (1.0, 1.0),
        ..b
    };
    let LmiVerdict::Infeasible(cert) = decide(&lmi, &one) else {
        panic!()
    };
    assert!(farkas_sup(&lmi, &one, &cert.directions) < 0.0);
    let mut neg = cert.directions.clone();
    neg[0].weight = -1.0;
    assert!(farkas_sup(&lmi, &one, &neg) >= 0.0);
    let mut swapped = cert.directions.clone();
    for d in &mut swapped {
        d.matrix = "P_V";
    }
    assert!(farkas_sup(&lmi, &one, &swapped) >= 0.0);
    let wide = AdmissibleBox {
        kappa: (1.0, 20.0),
        ..b
    };
    assert!(farkas_sup(&lmi, &wide, &cert.directions) >= 0.0);
    let LmiVerdict::Feasible(f) = decide(&lmi, &b) else {
        panic!()
    };
    assert!(certify_point(&lmi, f.c1, f.c2, 1.0).is_none());
    let unstable = HoverController::thesis().with_gains(&Gains {
        kr: -Gains::THESIS.kr,
        ..Gains::THESIS
    });
    let (bad, _) = HoverLmi::new(&unstable);
    assert!(certify_point(&bad, f.c1, f.c2, f.kappa).is_none());
    assert!(!decide(&bad, &b).is_feasible());
}

/// Independent of the quadratic-form algebra: V̇ = ∇V·f along the model's own closed-loop field
/// at a small state εu, by a central difference of V along f. At κ = 1 the top eigenvector of
/// AᵀP + PA gives V̇ > 0; at the certified κ-free point V̇ < 0 along random directions.
#[test]
fn vdot_along_the_closed_loop_field_agrees_in_sign() {
    use super::super::hover_quadratic::v_value;
    use model::linearization::error_field;
    let c = HoverController::thesis();
    let r = Reference::hover_at(Vector3::zeros());
    let req = linearize(&c, &r).equilibrium_attitude;
    let (lmi, b) = thesis();
    let vdot = |x: &SVector<f64, 12>, y: (f64, f64, f64)| {
        let f = error_field(&c, &r, &req, x);
        let h = 1e-7;
        (v_value(&c, &r, &req, &(x + f * h), y) - v_value(&c, &r, &req, &(x - f * h), y))
            / (2.0 * h)
    };
    let (c1, c2) = (0.5 * (b.c1.0 + b.c1.1), 0.5 * (b.c2.0 + b.c2.1));
    let (_, _, n) = lmi.margin(y_of(c1, c2, 1.0));
    let e = n.symmetric_eigen();
    let k = (0..12)
        .min_by(|&i, &j| e.eigenvalues[i].total_cmp(&e.eigenvalues[j]))
        .unwrap();
    assert!(e.eigenvalues[k] < 0.0);
    let x = e.eigenvectors.column(k).into_owned() * 1e-3;
    assert!(vdot(&x, (c1, c2, 1.0)) > 0.0);
    let LmiVerdict::Feasible(f) = decide(&lmi, &b) else {
        panic!()
    };
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(5);
    for _ in 0..50 {
        let u = SVector::<f64, 12>::from_fn(|_, _| rand::Rng::random::<f64>(&mut rng) - 0.5);
        let x = u.normalize() * 1e-3;
        assert!(vdot(&x, (f.c1, f.c2, f.kappa)) < 0.0);
    }
}

#[test]
fn the_search_examines_every_corner_of_the_box() {
    // On a small box the margin is nearly affine, so its maximum is at a corner: the search's grid
    // includes both ends of each range, so its best margin is at least the margin at every corner.
    let (lmi, b) = thesis();
    let mid = |(lo, hi): (f64, f64)| 0.5 * (lo + hi);
    let (c1, c2) = (mid(b.c1), mid(b.c2));
    let small = AdmissibleBox {
        c1: (c1, c1 * (1.0 + 1e-3)),
        c2: (c2, c2 * (1.0 + 1e-3)),
        kappa: (2.0, 2.0 * (1.0 + 1e-3)),
        ..b
    };
    let (_, best) = search(&lmi, &small);
    for &a in &[small.c1.0, small.c1.1] {
        for &c in &[small.c2.0, small.c2.1] {
            for &k in &[small.kappa.0, small.kappa.1] {
                let corner = lmi.margin(y_of(a, c, k)).0;
                assert!(
                    best >= corner - 1e-12 * corner.abs(),
                    "corner ({a}, {c}, {k}): {corner} > best {best}"
                );
            }
        }
    }
}

/// The verdict's predicates name its variant (each true for exactly one of the three), so the
/// callers that branch on them (the audit's κ verdicts, the negative controls) read what was decided.
#[test]
fn the_verdict_predicates_name_the_variant() {
    let feasible = LmiVerdict::Feasible(FeasiblePoint {
        c1: 0.1,
        c2: 0.2,
        kappa: 3.0,
        lambda_min_p: 1.0,
        lambda_max_vdot_form: -1.0,
        p_pivot: 0.5,
        vdot_pivot: 0.5,
    });
    let infeasible = LmiVerdict::Infeasible(Infeasibility {
        directions: Vec::new(),
        certified_sup: -1.0,
        best_margin: -0.5,
        best: (0.1, 0.2, 1.0),
    });
    let neither = LmiVerdict::Inconclusive {
        best: (0.1, 0.2, 1.0),
        best_margin: 0.0,
        why: String::new(),
    };
    assert!(feasible.is_feasible() && !feasible.is_infeasible());
    assert!(!infeasible.is_feasible() && infeasible.is_infeasible());
    assert!(!neither.is_feasible() && !neither.is_infeasible());
}

/// The LMI of the exact matrices H_0…H_3 and A (point enclosures) on c1, c2 ∈ [0, 1], κ ∈ `kappa`.
fn exact_lmi(h: [M12; 4], a: M12, kappa: (f64, f64)) -> (HoverLmi, AdmissibleBox) {
    let enc = |m: &M12| IMat::from_fn(12, |i, j| point(m[(i, j)]));
    let lmi = HoverLmi {
        h_enc: [enc(&h[0]), enc(&h[1]), enc(&h[2]), enc(&h[3])],
        a_enc: enc(&a),
        h,
        a,
    };
    let b = AdmissibleBox {
        c1: (0.0, 1.0),
        c2: (0.0, 1.0),
        kappa,
        c2_source: "test",
    };
    (lmi, b)
}

/// The zero LMI (P_V = 0, A = 0: every Farkas sum is exactly 0) on the box c1, c2 ∈ [0, 1], κ = 1.
fn zero_lmi() -> (HoverLmi, AdmissibleBox) {
    exact_lmi([M12::zeros(); 4], M12::zeros(), (1.0, 1.0))
}

/// A Farkas sum that is only ≤ 0 certifies nothing: for the zero LMI (P_V = 0 and A = 0, so
/// Σ w_i u_iᵀM_i(y)u_i is exactly 0 at every vertex) `decide` must answer Inconclusive — the same
/// rule the negative controls apply to a tampered certificate (sup ≥ 0 rejects), and the
/// certificate's own statement (certified_sup < 0).
#[test]
fn a_farkas_sum_of_exactly_zero_is_no_certificate() {
    let (lmi, b) = zero_lmi();
    let v = decide(&lmi, &b);
    assert!(matches!(v, LmiVerdict::Inconclusive { .. }), "{:?}", v);
}

/// The pending enclosure is each entry ± PENDING_RELATIVE_RADIUS × the largest entry (not of the
/// entry itself, and not divided by it): with entries up to 10³ the radius is 10⁻⁶ everywhere.
#[test]
fn the_pending_enclosure_has_the_relative_radius_of_the_largest_entry() {
    let m = M12::from_fn(|i, j| {
        if i == j {
            1000.0
        } else {
            0.5 - (i + j) as f64 * 1e-2
        }
    });
    let e = enclose_pending(&m);
    let r = PENDING_RELATIVE_RADIUS * 1000.0;
    for i in 0..12 {
        for j in 0..12 {
            let v = e.at(i, j);
            assert!(v.contains(m[(i, j)] - 0.99 * r) && v.contains(m[(i, j)] + 0.99 * r));
            assert!(v.wid() <= 2.0 * r * (1.0 + 1e-6), "({i}, {j}): {v:?}");
        }
    }
}

/// A Farkas direction with a NaN or negative weight, or not of length 12, is no certificate: the
/// sup is +∞ (a NaN would otherwise propagate into the comparison sup < 0, and a negative weight
/// flips an inequality). One valid direction on the zero LMI has sup 0.
#[test]
fn a_farkas_direction_with_a_bad_weight_or_length_certifies_nothing() {
    let (lmi, b) = zero_lmi();
    let dir = |weight: f64, len: usize| Direction {
        weight,
        matrix: "P_V",
        u: vec![1.0; len],
    };
    assert_eq!(farkas_sup(&lmi, &b, &[dir(1.0, 12)]), 0.0);
    for bad in [dir(f64::NAN, 12), dir(-1.0, 12), dir(1.0, 11)] {
        assert_eq!(farkas_sup(&lmi, &b, &[bad]), f64::INFINITY);
    }
}

/// The negative controls pass only if every one that applies was rejected: either Krawczyk
/// control accepted, or a witness or widened Farkas control accepted, fails the set.
#[test]
fn every_applicable_negative_control_must_be_rejected() {
    let all = NegativeControls {
        small_box_rejected: true,
        moved_box_rejected: true,
        witness_at_kappa_one_rejected: None,
        farkas_widened_rejected: Some(true),
    };
    assert!(all.all_rejected());
    for broken in [
        NegativeControls {
            small_box_rejected: false,
            ..all
        },
        NegativeControls {
            moved_box_rejected: false,
            ..all
        },
        NegativeControls {
            witness_at_kappa_one_rejected: Some(false),
            ..all
        },
        NegativeControls {
            farkas_widened_rejected: Some(false),
            ..all
        },
    ] {
        assert!(!broken.all_rejected(), "{broken:?}");
    }
}

/// A diagonal LMI that depends on c1 only: P_V = diag(d(c1)) with the given affine diagonal
/// (constant, slope in c1), the rest of the diagonal 1, and A = −I (so −(AᵀP + PA) = 2P_V and
/// the margin is λ_min(P_V) wherever P_V ≻ 0), on c1 ∈ [0, 1], c2 ∈ [0, 1], κ ∈ [1, 2].
fn diagonal_lmi(diag: &[(f64, f64)]) -> (HoverLmi, AdmissibleBox) {
    let mut h0 = M12::identity();
    let mut h1 = M12::zeros();
    for (i, &(constant, slope)) in diag.iter().enumerate() {
        h0[(i, i)] = constant;
        h1[(i, i)] = slope;
    }
    exact_lmi(
        [h0, h1, M12::zeros(), M12::zeros()],
        -M12::identity(),
        (1.0, 2.0),
    )
}

/// The zooming search keeps the maximiser in its window: with λ_min(P_V) = min(c1, 0.37 + 100 (0.37 − c1))
/// (a peak at c1 = 0.37, gentle on the left and steep on the right) the best first-grid point is
/// c1 = 0.25, a whole cell (0.125) from the peak, so each zoom must reach more than one cell either
/// side of its best point. The search finds the peak's value to 10⁻³.
#[test]
fn the_search_finds_an_off_grid_peak_a_cell_from_its_best_grid_point() {
    let (lmi, b) = diagonal_lmi(&[(0.0, 1.0), (37.37, -100.0)]);
    let ((c1, _, _), t) = search(&lmi, &b);
    assert!(
        (t - 0.37).abs() < 1e-3 && (c1 - 0.37).abs() < 1e-3,
        "c1 {c1}, margin {t}"
    );
}

/// A single Farkas direction gets the whole weight (the simplex has one point).
#[test]
fn a_single_farkas_direction_gets_weight_one() {
    let (lmi, b) = diagonal_lmi(&[(-0.5, 0.0)]);
    let mut u = vec![0.0; 12];
    u[0] = 1.0;
    let mut dirs = vec![Direction {
        weight: 0.0,
        matrix: "P_V",
        u,
    }];
    farkas_weights(&lmi, &b, &mut dirs);
    assert_eq!(dirs[0].weight, 1.0);
    // P_V has −0.5 on its diagonal everywhere: that direction alone refutes the LMI.
    assert!(farkas_sup(&lmi, &b, &dirs) < 0.0);
}

/// Infeasibility that needs a mix: P_V = diag(c1 − 0.5, 4.5 − 10 c1, 1, …) is ≻ 0 nowhere (c1 > 0.5
/// and c1 < 0.45), but each of e1, e2 alone is positive at one end of c1 ∈ [0, 1]; only weights near
/// (10/11, 1/11) give a negative sum at both ends (at best −0.5/11 ≈ −0.045): the subgradient step
/// must follow the vertex where the weighted sum is largest. The weights found certify it.
#[test]
fn the_farkas_weights_find_the_mix_that_refutes_the_lmi() {
    let (lmi, b) = diagonal_lmi(&[(-0.5, 1.0), (4.5, -10.0)]);
    let dir = |k: usize| {
        let mut u = vec![0.0; 12];
        u[k] = 1.0;
        Direction {
            weight: 0.0,
            matrix: "P_V",
            u,
        }
    };
    let mut dirs = vec![dir(0), dir(1)];
    farkas_weights(&lmi, &b, &mut dirs);
    let sup = farkas_sup(&lmi, &b, &dirs);
    let weights: Vec<f64> = dirs.iter().map(|d| d.weight).collect();
    assert!(sup < -0.04, "weights {weights:?}: sup {sup}");
    assert!(decide(&lmi, &b).is_infeasible());
}

/// The feasibility search runs strictly inside the open intervals: each is inset by
/// [`INTERIOR_INSET`] of its own width at both ends; κ's range is kept.
#[test]
fn the_interior_box_is_inset_by_a_fraction_of_each_width() {
    let b = AdmissibleBox {
        c1: (0.0, 0.5),
        c2: (2.0, 4.0),
        kappa: (1.0, 3.0),
        c2_source: "test",
    };
    let i = interior(&b);
    let close = |x: f64, y: f64| (x - y).abs() <= 1e-15 * y.abs().max(1.0);
    let (w1, w2) = (0.5 * INTERIOR_INSET, 2.0 * INTERIOR_INSET);
    assert!(close(i.c1.0, w1) && close(i.c1.1, 0.5 - w1), "{:?}", i.c1);
    assert!(
        close(i.c2.0, 2.0 + w2) && close(i.c2.1, 4.0 - w2),
        "{:?}",
        i.c2
    );
    assert_eq!(i.kappa, b.kappa);
}
