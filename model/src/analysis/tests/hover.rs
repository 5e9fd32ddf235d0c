//! Tests of Ch. 4: the hover conditions (4.2)–(4.8), the margin search, stuck rotors and failures.

use super::*;

#[test]
fn fewer_than_four_rotors_never_hover_prop_4_4() {
    let mut rng = Rng(23);
    for _ in 0..150 {
        let n = 1 + (rng.next() * 3.0) as usize;
        let a = Analysis::of(&random_platform(&mut rng, n));
        assert!(a.structure.f.rank <= n);
        assert!(!a.hover.enough_rotors);
        assert!(
            !a.hover.statically_hoverable && !a.hover.definition_4_4,
            "{:?}",
            a.hover
        );
        assert!(!a.hover.positive_kernel.holds || a.structure.f2.rank < 3);
    }
    // Every double failure of the thesis quadrotor and every single one leave < 4 rotors: not hoverable.
    let rows = failure_table(&Platform::thesis_quadrotor(), 2, &HoverOptions::default()).unwrap();
    assert_eq!(rows.len(), 4 + 6);
    assert!(rows.iter().all(
        |r| !r.analysis.hover.statically_hoverable && r.analysis.hover.controllable_rotors < 4
    ));
}

#[test]
fn hover_conditions_agree_with_each_other_on_random_platforms() {
    let mut rng = Rng(31);
    let (mut hoverable, mut not) = (0, 0);
    for _ in 0..60 {
        let n = 4 + (rng.next() * 5.0) as usize;
        let p = random_platform(&mut rng, n);
        let a = Analysis::of(&p);
        let h = &a.hover;
        assert!(
            h.positive_kernel.solver_failure.is_none() && h.any_moment.solver_failure.is_none()
        );
        // [11]: (4.2) ⇔ (3.1) ∧ (4.3), decided by different LPs.
        assert_eq!(
            h.any_moment.holds,
            h.rank_f2_full && h.positive_kernel.holds,
            "{p:?}"
        );
        // (4.6) is dim 𝔉_B ≥ 1 and (4.5) implies it.
        assert_eq!(h.kernel_thrust, a.structure.free_force_space.dim() >= 1);
        assert!(!h.nonnegative_kernel_thrust.holds || h.kernel_thrust);
        // Prop 4.2 with a positive margin forces u > 0 in ker F2, i.e. (4.3).
        if h.statically_hoverable {
            assert!(h.positive_kernel.holds && h.definition_4_4);
            hoverable += 1;
        } else {
            not += 1;
        }
        if let Some(s) = &h.solution {
            let f = &a.allocation.f1 * &s.hover_input;
            let m = &a.allocation.f2 * &s.hover_input;
            let mg = p.mass * p.gravity;
            assert!(m.norm() < 1e-9 * a.structure.f2.reference * s.hover_input.norm());
            assert!((f.norm() - mg).abs() < 1e-9 * mg, "‖F1 u‖ = mg");
            assert!(
                (DVector::from_column_slice(s.d_star.as_slice()) - &f / f.norm()).norm() < 1e-9,
                "(4.9)"
            );
            assert!((s.b_hat.norm() - 1.0).abs() < 1e-12);
            let (margin, _) = InputLimits::of(&p).margin(&s.hover_input);
            assert_eq!(margin, s.margin);
        }
    }
    assert!(hoverable > 5 && not > 5, "{hoverable} hoverable, {not} not");
}

#[test]
fn margin_search_beats_sampled_kernel_inputs() {
    // dim ker F2 > 1: no sampled zero-moment hover input may have a larger margin than the search found.
    let mut rng = Rng(5);
    for name in ["star_hexarotor_tilted", "y_hexarotor", "tilted_pentarotor"] {
        let p = example(name);
        let alloc = Allocation::new(&p);
        let best = hover_direction(&p, &alloc).unwrap();
        assert!(best.kernel_dim >= 2);
        let b2 = crate::allocation::kernel_basis(&alloc.f2);
        let limits = InputLimits::of(&p);
        let mg = p.mass * p.gravity;
        for _ in 0..2000 {
            let c =
                DVector::from_iterator(b2.ncols(), (0..b2.ncols()).map(|_| rng.range(-1.0, 1.0)));
            let u = &b2 * c;
            let u = &u * (mg / (&alloc.f1 * &u).norm());
            for u in [u.clone(), -u] {
                assert!(
                    limits.margin(&u).0 <= best.margin + 1e-6,
                    "{name}: sample beats search"
                );
            }
        }
    }
}

#[test]
fn stuck_rotors_generalise_failures() {
    let p = example("y_hexarotor");
    let alloc = Allocation::new(&p);
    let options = HoverOptions::default();
    // Stuck at zero is the same as removed.
    let stuck = hover_with_stuck_rotors(&p, &alloc, &[(2, 0.0)], &options).unwrap();
    let removed = Analysis::with_failures(&p, &[2], &options).unwrap();
    let removed = removed.hover.solution.unwrap();
    assert!((stuck.margin - removed.margin).abs() < 1e-6);
    // Stuck at its own hover value: the old hover input is still feasible, so the margin cannot drop.
    let full = hover_direction(&p, &alloc).unwrap();
    let stuck = hover_with_stuck_rotors(&p, &alloc, &[(1, full.hover_input[0])], &options).unwrap();
    assert!(
        stuck.margin >= full.margin - 1e-6,
        "{} < {}",
        stuck.margin,
        full.margin
    );
    // Stuck at full thrust on a quadrotor: the remaining three rotors cannot balance it.
    let q = Platform::thesis_quadrotor();
    let qa = Allocation::new(&q);
    assert!(
        hover_with_stuck_rotors(&q, &qa, &[(1, 1500.0)], &options).is_none_or(|s| !s.within_limits)
    );
}

#[test]
fn single_failures_star_versus_y_hexarotor() {
    // With (2.3)–(2.4) and alternating k_i, the star hexarotor's ker F2 does not depend on α, β (the tilt
    // only rescales each rotor's moment column), so it inherits the standard PNPNPN hexarotor's loss of
    // (4.3) after any single failure. The Y hexarotor keeps it.
    let opts = HoverOptions::default();
    for name in ["star_hexarotor_tilted", "standard_hexarotor"] {
        let rows = failure_table(&example(name), 1, &opts).unwrap();
        assert_eq!(rows.len(), 6);
        assert!(
            rows.iter().all(|r| !r.analysis.hover.positive_kernel.holds
                && !r.analysis.hover.statically_hoverable)
        );
    }
    let rows = failure_table(&example("y_hexarotor"), 1, &opts).unwrap();
    assert!(rows.iter().all(|r| r.analysis.hover.statically_hoverable));
}

/// The full platform's force F1 u and moment F2 u of a stuck-rotor hover: u* in the stuck places,
/// the solution's hover input in the others (recomputed from the full F1, F2, not the problem's).
fn full_wrench(
    alloc: &Allocation,
    stuck: &[(usize, f64)],
    s: &HoverSolution,
) -> (Vector3<f64>, DVector<f64>) {
    let n = alloc.n();
    let mut u = DVector::zeros(n);
    let mut free = s.hover_input.iter();
    for (i, ui) in u.iter_mut().enumerate() {
        *ui = match stuck.iter().find(|&&(j, _)| j == i + 1) {
            Some(&(_, v)) => v,
            None => *free.next().unwrap(),
        };
    }
    let f = &alloc.f1 * &u;
    (Vector3::new(f[0], f[1], f[2]), &alloc.f2 * &u)
}

/// A rotor stuck at u* ≠ 0: the full input (u* in its place, the hover input elsewhere) balances the
/// moment and gives mg along d*, recomputed from the full platform's F1, F2.
#[test]
fn a_stuck_rotor_hover_balances_the_full_wrench() {
    let p = example("y_hexarotor");
    let alloc = Allocation::new(&p);
    let full = hover_direction(&p, &alloc).unwrap();
    let stuck = [(1, 0.8 * full.hover_input[0])];
    let s = hover_with_stuck_rotors(&p, &alloc, &stuck, &HoverOptions::default()).unwrap();
    let mg = p.mass * p.gravity;
    let (f, m) = full_wrench(&alloc, &stuck, &s);
    assert!(m.norm() < 1e-9 * mg, "moment {m}");
    assert!(
        (f.norm() - mg).abs() < 1e-9 * mg,
        "‖F1 u‖ = {} ≠ mg = {mg}",
        f.norm()
    );
    assert!(
        (f / mg - s.d_star).norm() < 1e-9,
        "{f} vs d* = {}",
        s.d_star
    );
}

/// (4.7) with stuck rotors, where no hover exists: a rotor stuck so high that the zero-moment force
/// off 𝔉_B alone exceeds mg (ρ² < 0: the hexarotor's free rotors cannot cancel it), and two quadrotor
/// rotors stuck at unequal inputs (the two free rotors have rank F2 < 3 and cannot cancel the stuck
/// moment). Either the search reports no hover, or what it reports balances the full wrench.
#[test]
fn stuck_rotors_that_no_input_can_balance_give_no_hover() {
    let hex = example("y_hexarotor");
    let quad = Platform::thesis_quadrotor();
    let hex_full = hover_direction(&hex, &Allocation::new(&hex)).unwrap();
    let quad_full = hover_direction(&quad, &Allocation::new(&quad)).unwrap();
    let cases: [(&Platform, Vec<(usize, f64)>); 2] = [
        (&hex, vec![(1, 40.0 * hex_full.hover_input[0])]),
        (
            &quad,
            vec![
                (1, 0.5 * quad_full.hover_input[0]),
                (2, 1.5 * quad_full.hover_input[1]),
            ],
        ),
    ];
    for (p, stuck) in cases {
        let alloc = Allocation::new(p);
        let mg = p.mass * p.gravity;
        let s = hover_with_stuck_rotors(p, &alloc, &stuck, &HoverOptions::default());
        if let Some(s) = s {
            let (f, m) = full_wrench(&alloc, &stuck, &s);
            assert!(
                m.norm() < 1e-9 * mg && (f.norm() - mg).abs() < 1e-9 * mg,
                "{}, stuck {stuck:?}: a 'hover' with F1 u = {f}, F2 u = {m}",
                p.name
            );
        }
    }
}

/// Sec. 4.1: the thrust the verdict reports is the limiting rotor's c_f u_i. On the symmetric thesis
/// quadrotor every rotor carries the same thrust T, so T Σ_i ⟨ẑ_i, d*⟩ = mg (ẑ_i the unit columns of
/// F1); the verdict's T must satisfy it.
#[test]
fn the_thrust_limit_verdict_reports_the_rotor_thrust() {
    let p = Platform::thesis_quadrotor();
    let alloc = Allocation::new(&p);
    let s = hover_direction(&p, &alloc).unwrap();
    let u = &s.hover_input;
    assert!(
        u.max() - u.min() < 1e-9 * u.max(),
        "symmetric hover input {u}"
    );
    let v = ThrustLimitsVerdict::of(&p, &s);
    let along: f64 = alloc
        .f1
        .column_iter()
        .map(|c| {
            c.normalize()
                .dot(&DVector::from_column_slice(s.d_star.as_slice()))
        })
        .sum();
    let mg = p.mass * p.gravity;
    assert!(
        (v.thrust * along - mg).abs() < 1e-9 * mg,
        "T = {} N, T Σ⟨ẑ_i, d*⟩ = {} ≠ mg = {mg}",
        v.thrust,
        v.thrust * along
    );
}

/// Def. 4.2: four upright rotors all spinning the same way have rank F2 = 3, but every drag moment
/// has the same sign, so one of ±e3 (yaw one way or the other) is not F2 u for any u ≥ 0: (4.2)
/// fails, and so does (4.3), whichever way they all spin. The alternating quadrotor of the same
/// layout satisfies both.
#[test]
fn def_4_2_rotors_spinning_one_way_cannot_yaw_both_ways() {
    for k in [1, -1] {
        let mut one_way = layout(4, 0.0, 0.0, 0.0);
        one_way.directions = Some(vec![k; 4]);
        let h = Analysis::of(&from_layout(&one_way)).hover;
        assert!(h.rank_f2_full);
        assert!(
            !h.any_moment.holds && h.any_moment.solver_failure.is_none(),
            "k = {k}"
        );
        assert!(!h.positive_kernel.holds);
    }
    let h = Analysis::of(&from_layout(&layout(4, 0.0, 0.0, 0.0))).hover;
    assert!(h.any_moment.holds && h.positive_kernel.holds);
}

/// Prop 4.2.1: with rank F2 < 3 there is no hover point to report, even where a kernel direction
/// produces thrust ((4.6) holds): four upright rotors on one line have no moment about that line.
#[test]
fn without_rank_f2_3_no_hover_point_is_reported() {
    let rotors = (0..4)
        .map(|i| rotor([0.2 * i as f64 - 0.3, 0.0, 0.0], [0.0, 0.0, 1.0], i))
        .collect();
    let p = Platform::new("line", 1.0, Matrix3::identity() * 0.05, 9.81, rotors).unwrap();
    let a = Analysis::of(&p);
    let h = &a.hover;
    assert!(
        !h.rank_f2_full && h.kernel_thrust,
        "premises: rank F2 < 3, (4.6)"
    );
    assert!(h.solution.is_none() && h.thrust_limits.is_none() && !h.in_margin_set);
    assert!(!h.statically_hoverable);
    // The hover search itself refuses (its own guard, not only the analysis's): the kernel of F2
    // has dimension 2 and F1 maps it onto thrust, but the platform is outside the class.
    assert!(hover_direction(&p, &a.allocation).is_none());
}

/// With thrust_max low enough that the upper limits bind (about 4.4 N of hover thrust per rotor
/// against 5.5 N), the margin search still beats every sampled zero-moment hover input (4.8).
#[test]
fn margin_search_beats_sampled_inputs_when_the_upper_limits_bind() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/platforms/y_hexarotor.toml");
    let text = std::fs::read_to_string(path)
        .unwrap()
        .replace("thrust_max = 12.0", "thrust_max = 5.5");
    let p = Platform::from_toml(&text).unwrap();
    let alloc = Allocation::new(&p);
    let best = hover_direction(&p, &alloc).unwrap();
    assert!(best.kernel_dim >= 2 && best.margin > 0.0, "{best:?}");
    let limits = InputLimits::of(&p);
    // The binding limit is the upper one: the limiting rotor is nearer thrust_max than 0.
    let i = best.limiting_rotor - 1;
    assert!(limits.upper[i] - best.hover_input[i] < best.hover_input[i] - limits.lower[i]);
    no_sampled_hover_input_beats(&p, &alloc, &limits, best.margin, 11);
}

/// The hover residual is relative (moment / (σ_max(F2) ‖u‖), force / mg): at round-off also for a
/// 100-tonne version of the thesis platform, whose moments are of order 10⁷ N m.
#[test]
fn the_hover_residual_is_relative_at_any_scale() {
    let layout = Layout {
        arm_length: 5.25,
        thrust_max: f64::INFINITY,
        ..layout(4, 35.0, 25.0, 0.0)
    };
    let j = Matrix3::from_diagonal(&Vector3::new(5e3, 5.2e3, 8e3));
    let p = Platform::from_layout("heavy", 1e5, j, 9.81, &layout).unwrap();
    let s = hover_direction(&p, &Allocation::new(&p)).unwrap();
    assert!(s.residual < 1e-12, "{}", s.residual);
}

/// (4.8) with one rotor's thrust_max (4.0 N) below its share of the hover thrust (≈ 4.4 N): dim ker F2
/// = 3 leaves room to redistribute, so the margin LP must keep rotor 1 under its own upper limit
/// while the others take up the rest; the search still beats every sampled zero-moment input.
#[test]
fn the_margin_search_respects_one_binding_upper_limit() {
    let y = example("y_hexarotor");
    let mut rotors = y.rotors.clone();
    rotors[0].thrust_max = 4.0;
    let p = Platform::new(
        "Y hexarotor, rotor 1 limited",
        y.mass,
        y.inertia,
        y.gravity,
        rotors,
    )
    .unwrap();
    let alloc = Allocation::new(&p);
    let full = hover_direction(&y, &Allocation::new(&y)).unwrap();
    assert!(full.hover_input[0] * y.rotors[0].thrust_coefficient > 4.0);
    let best = hover_direction(&p, &alloc).unwrap();
    let thrust_1 = best.hover_input[0] * p.rotors[0].thrust_coefficient;
    assert!(
        best.within_limits && thrust_1 < 4.0,
        "{thrust_1} N, margin {}",
        best.margin
    );
    let limits = InputLimits::of(&p);
    no_sampled_hover_input_beats(&p, &alloc, &limits, best.margin, 13);
}

/// (4.8) on the flat standard hexarotor with unequal thrust_max (5–7 N against ≈ 4.1 N of hover thrust
/// each): every rotor is nearer its upper limit than 0, so the margin is set by the upper limits. rank F
/// = 4 < 6 leaves the margin LP two free directions at the hover force (on a tilted hexarotor u would be
/// fixed by the force and the LP's limit rows would not matter), and no point of a dense grid of
/// zero-moment hover inputs (u = B2 c scaled to ‖F1 u‖ = mg, c on a 20,000-point sphere) beats the search.
#[test]
fn the_margin_search_beats_a_dense_grid_when_unequal_upper_limits_bind() {
    let y = example("standard_hexarotor");
    let mut rotors = y.rotors.clone();
    for (r, t) in rotors.iter_mut().zip([5.0, 6.0, 6.5, 5.5, 7.0, 6.0]) {
        r.thrust_max = t;
    }
    let p = Platform::new(
        "Y hexarotor, unequal limits",
        y.mass,
        y.inertia,
        y.gravity,
        rotors,
    )
    .unwrap();
    let alloc = Allocation::new(&p);
    let best = hover_direction(&p, &alloc).unwrap();
    let limits = InputLimits::of(&p);
    for i in 0..6 {
        let u = best.hover_input[i];
        assert!(limits.upper[i] - u < u - limits.lower[i], "rotor {}", i + 1);
    }
    let b2 = crate::allocation::kernel_basis(&alloc.f2);
    assert_eq!(b2.ncols(), 3);
    let mg = p.mass * p.gravity;
    let count = 20_000;
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    let mut grid_best = f64::NEG_INFINITY;
    for k in 0..count {
        let z = 1.0 - 2.0 * (k as f64 + 0.5) / count as f64;
        let r = (1.0 - z * z).sqrt();
        let a = golden * k as f64;
        let u = &b2 * DVector::from_vec(vec![r * a.cos(), r * a.sin(), z]);
        let u = &u * (mg / (&alloc.f1 * &u).norm());
        for u in [u.clone(), -u] {
            grid_best = grid_best.max(limits.margin(&u).0);
        }
    }
    assert!(
        grid_best <= best.margin + 1e-6,
        "grid {grid_best} > search {}",
        best.margin
    );
    assert!(
        grid_best > best.margin - 0.01,
        "the grid is dense: {grid_best} vs {}",
        best.margin
    );
}

/// An unlimited rotor (thrust_max absent) survives `to_toml` → `from_toml` as unlimited, and so does the
/// hover analysis: with c_f = 1, f64::MAX / c_f read back as a finite input range used to make the
/// platform not hoverable.
#[test]
fn an_unlimited_platform_round_trips_through_toml_with_its_hover() {
    let layout = Layout {
        arm_length: 0.4,
        thrust_coefficient: 1.0,
        drag_coefficient: 0.2,
        thrust_max: f64::INFINITY,
        ..layout(4, 10.0, 0.0, 0.0)
    };
    let j = Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.05));
    let p = Platform::from_layout("c_f = 1", 2.5, j, 9.81, &layout).unwrap();
    let back = Platform::from_toml(&p.to_toml()).unwrap();
    assert_eq!(back.rotors, p.rotors);
    let (a, b) = (Analysis::of(&p), Analysis::of(&back));
    assert!(a.hover.statically_hoverable);
    assert_eq!(a.hover, b.hover);
}

/// (4.8): 2,000 random zero-moment hover inputs u = B2 c (scaled to ‖F1 u‖ = mg, both signs) have no
/// larger margin than the search's `margin`.
fn no_sampled_hover_input_beats(
    p: &Platform,
    alloc: &Allocation,
    limits: &InputLimits,
    margin: f64,
    seed: u64,
) {
    let b2 = crate::allocation::kernel_basis(&alloc.f2);
    let mg = p.mass * p.gravity;
    let mut rng = Rng(seed);
    for _ in 0..2000 {
        let c = DVector::from_iterator(b2.ncols(), (0..b2.ncols()).map(|_| rng.range(-1.0, 1.0)));
        let u = &b2 * c;
        let u = &u * (mg / (&alloc.f1 * &u).norm());
        for u in [u.clone(), -u] {
            assert!(
                limits.margin(&u).0 <= margin + 1e-6,
                "a sample beats the search"
            );
        }
    }
}

/// (4.8): the nominal input ū = mg/Σc_f, which is also the margin scale of an unlimited rotor, and the
/// range u_max − u_min that of a limited one.
#[test]
fn input_limits_scale_margins_by_the_range_or_the_nominal_input() {
    let y = example("y_hexarotor");
    let l = InputLimits::of(&y);
    let total_cf: f64 = y.rotors.iter().map(|r| r.thrust_coefficient).sum();
    let nominal = y.mass * y.gravity / total_cf;
    assert!(
        (l.nominal - nominal).abs() <= 1e-12 * nominal,
        "{} vs {nominal}",
        l.nominal
    );
    for (i, r) in y.rotors.iter().enumerate() {
        let (lo, hi) = r.input_limits();
        assert_eq!((l.lower[i], l.upper[i], l.scale[i]), (lo, hi, hi - lo));
    }
    let mut rotors = y.rotors.clone();
    rotors[2].thrust_max = f64::INFINITY;
    // A lower limit above 0: the scale is the range hi − lo, not hi.
    rotors[1].thrust_min = 2.0;
    let p = Platform::new("unlimited 3", y.mass, y.inertia, y.gravity, rotors).unwrap();
    let l = InputLimits::of(&p);
    assert_eq!(l.scale[2], nominal);
    let (lo, hi) = p.rotors[1].input_limits();
    assert!(
        lo > 0.0 && l.scale[1] == hi - lo,
        "{lo} {hi} {}",
        l.scale[1]
    );
}

/// (4.8): the margin of u is its smallest scaled distance to either limit, and the limiting rotor is
/// the one that attains it — here rotor 3 near its upper limit.
#[test]
fn the_margin_is_the_distance_to_the_nearer_limit() {
    let l = InputLimits {
        lower: vec![0.0; 4],
        upper: vec![10.0; 4],
        scale: vec![10.0; 4],
        nominal: 5.0,
    };
    let u = DVector::from_vec(vec![5.0, 4.0, 9.0, 6.0]);
    let (m, i) = l.margin(&u);
    assert!((m - 0.1).abs() < 1e-15 && i == 2, "{m} at {i}");
    let u = DVector::from_vec(vec![5.0, 0.5, 9.0, 6.0]);
    let (m, i) = l.margin(&u);
    assert!((m - 0.05).abs() < 1e-15 && i == 1, "{m} at {i}");
}

/// Stuck rotors: an index outside 1..=n names no rotor and is ignored (the hover is the full one),
/// instead of reading a column that does not exist.
#[test]
fn a_stuck_rotor_index_outside_the_platform_is_ignored() {
    let p = example("y_hexarotor");
    let alloc = Allocation::new(&p);
    let full = hover_direction(&p, &alloc).unwrap();
    for bad in [0usize, 7] {
        let s =
            hover_with_stuck_rotors(&p, &alloc, &[(bad, 3.0)], &HoverOptions::default()).unwrap();
        assert_eq!(s.hover_input.len(), 6, "index {bad}");
        assert!((s.margin - full.margin).abs() < 1e-9, "index {bad}");
    }
}

/// (4.8) with nonzero lower limits on the flat standard hexarotor (rank F = 4: the margin LP has two
/// free directions at each force, so its limit rows decide u — on a tilted hexarotor u is fixed by the
/// force): (a) thrust_min 3.5 N on every rotor against ≈ 4.1 N of hover thrust, so the lower limits
/// bind; (b) thrust_min 0, 2, 0, 3, 0, 1 N under thrust_max 5.5 N, so the upper limits bind while the
/// lower ones are nonzero and unequal. Each time every input stays within its limits, the limiting
/// rotor is nearer the limit that binds, and no sampled zero-moment hover input beats the search.
#[test]
fn the_margin_search_respects_nonzero_lower_limits() {
    let y = example("standard_hexarotor");
    for (case, lower_binds) in [("a", true), ("b", false)] {
        let mut rotors = y.rotors.clone();
        for (i, r) in rotors.iter_mut().enumerate() {
            if lower_binds {
                r.thrust_min = 3.5;
            } else {
                r.thrust_min = [0.0, 2.0, 0.0, 3.0, 0.0, 1.0][i];
                r.thrust_max = 5.5;
            }
        }
        let p = Platform::new(case, y.mass, y.inertia, y.gravity, rotors).unwrap();
        let alloc = Allocation::new(&p);
        let best = hover_direction(&p, &alloc).unwrap();
        let limits = InputLimits::of(&p);
        assert!(best.within_limits && best.margin > 0.0, "{case}: {best:?}");
        for i in 0..6 {
            let u = best.hover_input[i];
            assert!(
                u >= limits.lower[i] && u <= limits.upper[i],
                "{case}: rotor {}",
                i + 1
            );
        }
        let i = best.limiting_rotor - 1;
        let (to_lower, to_upper) = (
            best.hover_input[i] - limits.lower[i],
            limits.upper[i] - best.hover_input[i],
        );
        assert_eq!(to_lower < to_upper, lower_binds, "{case}");
        no_sampled_hover_input_beats(&p, &alloc, &limits, best.margin, 17);
    }
}

/// Stuck rotors: the reported residual measures the full wrench, the stuck rotors' moment included,
/// and is at round-off.
#[test]
fn a_stuck_rotor_hover_reports_a_round_off_residual() {
    let p = example("y_hexarotor");
    let alloc = Allocation::new(&p);
    let full = hover_direction(&p, &alloc).unwrap();
    let s = hover_with_stuck_rotors(
        &p,
        &alloc,
        &[(1, 0.8 * full.hover_input[0])],
        &HoverOptions::default(),
    )
    .unwrap();
    assert!(s.residual < 1e-9, "{}", s.residual);
}

/// Def 4.4 needs both (4.2) and (4.5): a platform whose only u ≥ 0 in ker F2 leaves a rotor off has a
/// nonnegative kernel thrust but no u > 0 in ker F2, so (4.2) fails and so does Def 4.4. Three upright
/// rotors at 120° whose drag moments cancel (drag 1, 1, 2 × 10⁻³ spinning +, +, −) and a fourth at the
/// centre, whose drag moment no other input can cancel: ker F2 = span{(1, 1, 1, 0)}.
#[test]
fn def_4_4_needs_any_moment_as_well_as_a_nonnegative_kernel_thrust() {
    let rotor = |azimuth: f64, radius: f64, drag: f64, direction: i8| Rotor {
        position: [radius * azimuth.cos(), radius * azimuth.sin(), 0.0],
        axis: [0.0, 0.0, 1.0],
        thrust_coefficient: 0.01,
        drag_coefficient: drag,
        direction,
        thrust_min: 0.0,
        thrust_max: 15.0,
    };
    let third = std::f64::consts::TAU / 3.0;
    let rotors = vec![
        rotor(0.0, 0.3, 0.001, 1),
        rotor(third, 0.3, 0.001, 1),
        rotor(2.0 * third, 0.3, 0.002, -1),
        rotor(0.0, 0.0, 0.001, 1),
    ];
    let p = Platform::new("kernel 1110", 1.0, Matrix3::identity() * 0.05, 9.81, rotors).unwrap();
    let h = Analysis::of(&p).hover;
    assert!(h.rank_f2_full && h.nonnegative_kernel_thrust.holds);
    assert!(!h.positive_kernel.holds && !h.any_moment.holds);
    assert!(!h.definition_4_4);
}

/// (4.5)'s value is max e_jᵀF1u/σ_max(F1) over u ≥ 0 in ker F2 with Σu = 1: on four upright rotors
/// (F1 = c_f e3 𝟙ᵀ, σ_max = 2c_f, ker F2 = span 𝟙) it is c_f/(2c_f) = ½, whatever c_f.
#[test]
fn eq_4_5_value_is_relative_to_the_largest_singular_value() {
    for cf in [0.01, 3.0] {
        let mut p = from_layout(&layout(4, 0.0, 0.0, 0.0));
        for r in &mut p.rotors {
            r.thrust_coefficient = cf;
        }
        let v = Analysis::of(&p).hover.nonnegative_kernel_thrust;
        assert!(
            v.holds && (v.value.unwrap() - 0.5).abs() < 1e-9,
            "c_f = {cf}: {v:?}"
        );
    }
}

/// (4.7) with dim 𝔉_B = 0: the thesis quadrotor with rotor 1 stuck at its own hover input leaves
/// three free rotors with ker F2 = {0}, so the zero-moment force is one point, mg d⋆ — a hover, with
/// the free rotors at the rest of the full hover input.
#[test]
fn a_stuck_rotor_hover_with_no_free_force_direction() {
    let q = Platform::thesis_quadrotor();
    let qa = Allocation::new(&q);
    let full = hover_direction(&q, &qa).unwrap();
    let stuck = [(1, full.hover_input[0])];
    let s = hover_with_stuck_rotors(&q, &qa, &stuck, &HoverOptions::default()).unwrap();
    assert_eq!((s.kernel_dim, s.free_dim), (0, 0));
    for i in 0..3 {
        assert!(
            (s.hover_input[i] - full.hover_input[i + 1]).abs() < 1e-9 * full.hover_input.norm()
        );
    }
    assert!((s.d_star - full.d_star).norm() < 1e-9);
}
