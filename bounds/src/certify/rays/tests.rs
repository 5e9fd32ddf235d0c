use super::*;
use crate::certify::region::RegionOptions;
use crate::certify::test_support::thesis_setup;

fn sampled_excess(
    w: &Whitened<'_>,
    lambda: f64,
    mu: f64,
    z: &[Interval; 12],
    s: Interval,
    n: usize,
) -> f64 {
    // max over samples of (V̇ + λV) − (−μ s² + 2 s ‖z‖ ‖h(0)‖), relative to s².
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(3);
    let h0 = w.h(&SVector::zeros()).norm();
    let mut worst = f64::NEG_INFINITY;
    for _ in 0..n {
        let zs = SVector::<f64, 12>::from_fn(|i, _| {
            rand::Rng::random_range(&mut rng, z[i].inf()..=z[i].sup())
        });
        let sv = rand::Rng::random_range(&mut rng, s.inf().max(1e-6)..=s.sup());
        let y = zs * sv;
        let vdot = 2.0 * y.dot(&w.h(&y)) + lambda * y.norm_squared();
        let bound = -mu * sv * sv + 2.0 * sv * zs.norm() * h0;
        worst = worst.max((vdot - bound) / (sv * sv));
    }
    worst
}

#[test]
fn a_proved_ray_margin_holds_at_sampled_points_and_a_false_one_is_refused() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let jl = JetLoop::new(&w);
    let hf = hover_form(&w, lambda).unwrap();
    assert!(hf.mu0 > 0.0, "S ≼ −μ₀ I at hover");
    let t = [0.0, 0.25, 0.5, 0.75, 1.0];
    // A whole face (ω) and a narrow box on a position face, where the test closes.
    let narrow = {
        let mut p = Vec::new();
        for k in 1..12 {
            p.push(k as u8 * 2 + 1);
            p.push(k as u8 * 2);
        }
        p
    };
    for (face, path, s_b) in [(19u8, vec![], 0.05), (1u8, narrow, 0.01)] {
        let (z, s) = ray_box(s_b, face, &path);
        let mu = ray_margin(&jl, &hf, lambda, &z, s, &t).expect("the ray test closes here");
        let excess = sampled_excess(&w, lambda, mu, &z, s, 400);
        assert!(
            excess <= 1e-9,
            "face {face}: V̇ + λV above the proved bound by {excess:e}"
        );
        // Negative control: a decay rate the samples refute is refused by the test.
        let false_lambda = lambda + 2.0 * (mu + 30.0);
        assert!(sampled_excess(&w, false_lambda, 0.0, &z, s, 400) > 0.0);
        assert!(ray_margin(&jl, &hf_with(&w, false_lambda), false_lambda, &z, s, &t).is_none());
    }
}

fn hf_with(w: &Whitened<'_>, lambda: f64) -> HoverForm {
    hover_form(w, lambda).unwrap()
}

#[test]
fn ray_boxes_tile_each_face_root() {
    // Two halvings of the same side give the four quarters; the face coordinate stays fixed.
    let (z, s) = ray_box(2.0, 7, &[1, 24, 25]);
    assert_eq!((z[3].inf(), z[3].sup()), (1.0, 1.0));
    assert_eq!((z[0].inf(), z[0].sup()), (0.0, 1.0));
    assert_eq!((s.inf(), s.sup()), (0.5, 1.0));
}

/// The 24 face roots are the 24 faces of the cube: face 2d + 1 is z_d = +1, face 2d is z_d = −1
/// (the other sides [−1, 1], s ∈ [0, R]); with a sign lost, the faces z_d = −1 would be missing and
/// half of the directions never examined.
#[test]
fn each_face_root_is_its_own_face_of_the_cube() {
    for face in 0..24u8 {
        let (z, s) = ray_box(2.0, face, &[]);
        let (d, sign) = ((face / 2) as usize, if face % 2 == 1 { 1.0 } else { -1.0 });
        for (i, zi) in z.iter().enumerate() {
            let want = if i == d { (sign, sign) } else { (-1.0, 1.0) };
            assert_eq!((zi.inf(), zi.sup()), want, "face {face}, side {i}");
        }
        assert_eq!((s.inf(), s.sup()), (0.0, 2.0));
    }
}

/// A [`HoverForm`] that makes the second-order bound useless (S = 10⁹ I, μ₀ = −10⁹, not used: every
/// term of [`quadratic_upper`] is ≥ 10⁹ on a face box, where ‖z‖ ≥ 1), so that [`ray_margin`] is
/// decided by the first-order (mean-value) bound alone.
fn first_order_only() -> HoverForm {
    HoverForm {
        s: std::array::from_fn(|i| std::array::from_fn(|j| point(if i == j { 1e9 } else { 0.0 }))),
        mu0: -1e9,
    }
}

#[test]
fn the_first_order_ray_bound_is_sound_and_pays_for_a_faster_decay() {
    // The mean-value bound alone proves the decrease on a thin ray box; the margin holds at sampled
    // points, and asking for decay λ + δ costs exactly δ·max‖z‖² of margin (G contains
    // +λ‖z‖², and its upper end is taken at the largest ‖z‖² of the box).
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let jl = JetLoop::new(&w);
    let hf = first_order_only();
    let t = [0.0, 0.25, 0.5, 0.75, 1.0];
    // A thin ray box, z = e_ω₃ (face 19) and s ∈ [0, 0.05]: the first-order bound is an interval
    // evaluation and closes where the dependency problem is small (not on wide face boxes).
    let z: [Interval; 12] = std::array::from_fn(|i| point(if i == 9 { 1.0 } else { 0.0 }));
    let s = interval(0.0, 0.05).unwrap();
    let mu = ray_margin(&jl, &hf, lambda, &z, s, &t).expect("the first-order bound closes here");
    assert!(sampled_excess(&w, lambda, mu, &z, s, 400) <= 1e-9);
    let max_norm_sq = z.iter().map(|v| v.mag().powi(2)).sum::<f64>();
    let delta = 0.25 * mu / max_norm_sq;
    let mu_faster = ray_margin(&jl, &hf, lambda + delta, &z, s, &t).expect("still closes");
    let paid = mu - mu_faster;
    assert!(
        (paid - delta * max_norm_sq).abs() <= 1e-9 * mu,
        "margin {mu} → {mu_faster}: paid {paid}, expected {}",
        delta * max_norm_sq
    );
}

#[test]
fn ray_split_side_halves_the_widest_z_side_or_the_radius() {
    // Face 5 (d = 2): z_2 is fixed and never split; z_7 is the widest free side.
    let (mut z, s) = ray_box(1.0, 5, &[]);
    for (i, zi) in z.iter_mut().enumerate() {
        if i != 2 {
            *zi = interval(0.0, if i == 7 { 0.5 } else { 0.125 }).unwrap();
        }
    }
    z[2] = interval(-10.0, 10.0).unwrap();
    // s is relatively narrow (width 0.1 of root 1): half the widest z side (0.25) beats it.
    let narrow_s = interval(0.4, 0.5).unwrap();
    assert_eq!(split_side(5, &z, narrow_s, 1.0, 1.0), 7);
    // The whole radius (relative width 1) beats every half z side.
    assert_eq!(split_side(5, &z, s, 1.0, 1.0), S_DIM);
}

#[test]
fn the_ray_search_closes_near_hover_within_its_budget_and_stops_beyond() {
    // Experimental: on the thesis loop the ray search closes only very near hover (every face
    // root decreasing at c = 1e-8) and not in 12 dimensions further out (module doc): there it
    // must stop at its box budget and say so.
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let rs = RaySetup::new(&w, lambda).unwrap();
    let opts = RegionOptions {
        lambda,
        t_splits: vec![0.0, 0.5, 1.0],
        max_boxes: 100,
        max_depth: 60,
        bisection_steps: 0,
        split: Default::default(),
        second_order: false,
    };
    let ray = RayOptions::default();
    let seen = std::cell::Cell::new(0usize);
    let near = certify_rays(&rs, 1e-8, &opts, &ray, &|n| seen.set(n)).expect("closes at 1e-8");
    assert_eq!(near.leaves.len(), 24);
    assert!(near.boxes_examined <= opts.max_boxes && seen.get() == near.boxes_examined);
    // h(0) ≠ 0 in rounding, so the decrease is proved only outside a ball of radius ρ > 0.
    assert!(
        rs.h0 > 0.0 && near.inner_radius > 0.0,
        "ρ {}",
        near.inner_radius
    );
    assert!(certify_rays(&rs, 1e-4, &opts, &ray, &|n| seen.set(n)).is_none());
    assert!(seen.get() <= opts.max_boxes);
    // The level search brackets up from 1e-8 by ×4 and keeps the largest level that closed.
    let best = largest_ray_level(&rs, 1e-8, &opts, &ray, &|_| {}).expect("a level closes");
    assert!(best.c >= 1e-8 && best.c < 1e-4, "c {}", best.c);
}

/// `max_depth` is "at most this many halvings from the root": at c = 1.6e-6 (above the level at
/// which every face root closes unsplit, ≈ 1.3e-6) the partition needs a few splits; the search
/// closes with the cap at its deepest leaf and not with one halving less.
#[test]
fn a_ray_level_closes_within_its_depth_cap_and_not_below() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let rs = RaySetup::new(&w, lambda).unwrap();
    let mut opts = RegionOptions {
        lambda,
        t_splits: vec![0.0, 0.5, 1.0],
        max_boxes: 200,
        max_depth: 60,
        bisection_steps: 0,
        split: Default::default(),
        second_order: false,
    };
    let ray = RayOptions::default();
    let c = 1.6e-6;
    let r = certify_rays(&rs, c, &opts, &ray, &|_| {}).expect("closes with splits");
    let deepest = r.leaves.iter().map(|l| l.path.len()).max().unwrap();
    assert!(
        deepest > 0 && r.leaves.len() > 24,
        "{deepest}, {}",
        r.leaves.len()
    );
    opts.max_depth = deepest;
    let capped = certify_rays(&rs, c, &opts, &ray, &|_| {}).expect("closes at its own depth");
    assert_eq!(capped.leaves, r.leaves);
    opts.max_depth = deepest - 1;
    assert!(certify_rays(&rs, c, &opts, &ray, &|_| {}).is_none());
}

/// `quadratic_upper`'s third bound, −μ₀ min‖z‖² (S ≼ −μ₀I), is what decides on a face box away
/// from 0 when the off-diagonal of S makes the interval forms loose: S = −I + 0.01 (off the
/// diagonal), μ₀ = 1 − 0.11, z_d = 1 and the other sides in [0.5, 1], so min‖z‖² = 3.75. The bound
/// is sound (above zᵀSz at points of the box) and no larger than −μ₀ · 3.75.
#[test]
fn the_eigenvalue_bound_decides_on_a_face_box_away_from_zero() {
    let hf = HoverForm {
        s: std::array::from_fn(|i| {
            std::array::from_fn(|j| point(if i == j { -1.0 } else { 0.01 }))
        }),
        mu0: 0.89,
    };
    let z: [Interval; 12] = std::array::from_fn(|i| {
        if i == 0 {
            point(1.0)
        } else {
            interval(0.5, 1.0).unwrap()
        }
    });
    let bound = quadratic_upper(&hf, &z);
    assert!(bound <= -0.89 * 3.75 * (1.0 - 1e-12), "{bound}");
    for k in 0..64u32 {
        let x: Vec<f64> = (0..12)
            .map(|i| {
                if i == 0 || (k >> (i % 6)) & 1 == 1 {
                    1.0
                } else {
                    0.5
                }
            })
            .collect();
        let form: f64 = (0..12)
            .flat_map(|i| (0..12).map(move |j| (i, j)))
            .map(|(i, j)| x[i] * x[j] * if i == j { -1.0 } else { 0.01 })
            .sum();
        assert!(form <= bound, "{form} > {bound}");
    }
}

/// The first-order bound's λ term is λ‖z‖² (G contains +λ‖z‖²): on a thin direction with
/// ‖z‖² = 1.25 (z_9 = 1, z_10 = ½, the rest 0: a thin box of face 19), asking for decay λ + δ costs
/// δ · 1.25 of margin, not δ (a direction of norm 1 cannot tell λ‖z‖² from λ/‖z‖²).
#[test]
fn the_first_order_bound_pays_lambda_times_the_squared_norm() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let jl = JetLoop::new(&w);
    let hf = first_order_only();
    let t = [0.0, 0.25, 0.5, 0.75, 1.0];
    let z: [Interval; 12] = std::array::from_fn(|i| {
        point(match i {
            9 => 1.0,
            10 => 0.5,
            _ => 0.0,
        })
    });
    let s = interval(0.0, 0.05).unwrap();
    let mu = ray_margin(&jl, &hf, lambda, &z, s, &t).expect("the first-order bound closes here");
    let delta = 0.25 * mu / 1.25;
    let mu_faster = ray_margin(&jl, &hf, lambda + delta, &z, s, &t).expect("still closes");
    let paid = mu - mu_faster;
    assert!(
        (paid - delta * 1.25).abs() <= 1e-9 * mu,
        "margin {mu} → {mu_faster}: paid {paid}, expected {}",
        delta * 1.25
    );
}

/// Soundness of [`quadratic_upper`]: above zᵀSz at random points of random boxes, for random
/// symmetric S that are negative definite (μ₀ proved) and indefinite (μ₀ not proved, so the
/// eigenvalue bound must not be used), on boxes around 0 and off it (where the centred form's
/// cross term decides).
#[test]
fn quadratic_upper_is_an_upper_bound_of_the_form_on_every_box() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(123);
    let (mut proved, mut unproved) = (0, 0);
    for trial in 0..200 {
        let shift = if trial % 2 == 0 { -4.0 } else { 0.0 };
        let mut m = [[0.0f64; 12]; 12];
        for i in 0..12 {
            for j in 0..=i {
                let v = rng.random_range(-1.0..1.0);
                m[i][j] = v;
                m[j][i] = v;
            }
            m[i][i] += shift;
        }
        let hf = HoverForm::new(std::array::from_fn(|i| {
            std::array::from_fn(|j| point(m[i][j]))
        }));
        if hf.mu0 > 0.0 {
            proved += 1
        } else {
            unproved += 1
        }
        // Unit boxes and small ones near 0 (there mᵀSm is small against the cross term 2(Sm)ᵀ(z − m)).
        let scale = if trial % 4 < 2 { 1.0 } else { 0.1 };
        let z: [Interval; 12] = std::array::from_fn(|_| {
            let lo = scale * rng.random_range(-1.0..1.0);
            interval(lo, lo + scale * rng.random_range(0.0..0.5)).unwrap()
        });
        let bound = quadratic_upper(&hf, &z);
        for _ in 0..64 {
            let x: Vec<f64> = z
                .iter()
                .map(|zi| rng.random_range(zi.inf()..=zi.sup()))
                .collect();
            let form: f64 = (0..12)
                .flat_map(|i| (0..12).map(move |j| (i, j)))
                .map(|(i, j)| x[i] * m[i][j] * x[j])
                .sum();
            assert!(
                form <= bound + 1e-9 * (1.0 + form.abs()),
                "trial {trial}: {form} > {bound} (μ₀ {})",
                hf.mu0
            );
        }
    }
    assert!(
        proved > 50 && unproved > 50,
        "{proved} proved, {unproved} not"
    );
}

/// The first-order bound encloses Dh over the whole segment [0, y] (each piece's t-interval times
/// the radius interval), not at the pieces' start: with one piece t ∈ [0, 1] on the thin ω₃ ray,
/// every margin it proves holds at sampled points, for radii out to where the nonlinearity shows
/// (on the first attitude coordinate's ray, face 13, the samples refute the decrease for s ≤ 128; a bound taken at t = 0 alone, i.e.
/// at A, would still claim it).
#[test]
fn the_first_order_ray_bound_encloses_the_whole_segment() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let jl = JetLoop::new(&w);
    let hf = first_order_only();
    let (mut proved_boxes, mut refuted_boxes) = (0, 0);
    for face in [19u8, 1, 7, 13] {
        let d = (face / 2) as usize;
        let z: [Interval; 12] = std::array::from_fn(|i| point(if i == d { 1.0 } else { 0.0 }));
        for s_hi in [0.05, 0.5, 2.0, 8.0, 32.0, 128.0] {
            let s = interval(0.0, s_hi).unwrap();
            let proved = ray_margin(&jl, &hf, lambda, &z, s, &[0.0, 1.0]);
            let excess = sampled_excess(&w, lambda, proved.unwrap_or(0.0), &z, s, 400);
            if proved.is_some() {
                assert!(
                    excess <= 1e-9,
                    "face {face}, s ≤ {s_hi}: {proved:?} but excess {excess:e}"
                );
                proved_boxes += 1;
            } else if excess > 0.0 {
                refuted_boxes += 1;
            }
        }
    }
    // Both sides are exercised: boxes the bound proves, and a box the samples refute (face 13 out to
    // s = 128), which a bound taken at t = 0 alone would have proved.
    assert!(
        proved_boxes > 10 && refuted_boxes >= 1,
        "{proved_boxes} proved, {refuted_boxes} refuted"
    );
}
