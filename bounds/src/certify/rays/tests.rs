use super::*;
use crate::certify::CertifyOptions;
use crate::certify::region::RegionOptions;
use crate::certify::test_support::thesis_setup;

/// The ray search's setup of the whitened loop `w` with decay rate `lambda`.
fn ray_setup<'a>(w: &'a Whitened<'a>, lambda: f64) -> RaySetup<'a> {
    RaySetup {
        w,
        jl: JetLoop::new(w),
        hf: hover_form(w, lambda).unwrap(),
        h0: crate::certify::region::residual_norm(w).unwrap(),
    }
}

/// Diagnostics (not a check): `cargo test --release -p bounds --lib rays::tests::diagnose -- --ignored --nocapture`.
#[test]
#[ignore]
fn diagnose_rays() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let rs = ray_setup(&w, lambda);
    let mut opts = RegionOptions {
        lambda,
        t_splits: vec![0.0, 0.25, 0.5, 0.75, 1.0],
        max_boxes: 20000,
        max_depth: 60,
        bisection_steps: 0,
        split: Default::default(),
        second_order: false,
    };
    let sw: f64 = std::env::var("SW")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    if let Ok(n) = std::env::var("NT") {
        let n: usize = n.parse().unwrap();
        opts.t_splits = (0..=n).map(|k| k as f64 / n as f64).collect();
    }
    let cs: Vec<f64> = std::env::var("CS")
        .map(|s| s.split(',').map(|x| x.parse().unwrap()).collect())
        .unwrap_or(vec![1e-3, 1e-2, 1e-1, 1.0]);
    for c in cs {
        let t = std::time::Instant::now();
        let r = certify_rays(&rs, c, &opts, &RayOptions { s_weight: sw }, &|_| {});
        eprintln!(
            "c {c:e}: {:?} in {:?}",
            r.map(|r| (r.leaves.len(), r.boxes_examined, r.inner_radius)),
            t.elapsed()
        );
    }
}

/// Diagnostics: the two bounds on single ray boxes (`--ignored --nocapture probe_rays`).
#[test]
#[ignore]
fn probe_rays() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let jl = JetLoop::new(&w);
    let s_mat = hover_form(&w, lambda).unwrap();
    eprintln!("mu0 {}", s_mat.mu0);
    let t = [0.0, 0.25, 0.5, 0.75, 1.0];
    for face in [1u8, 13, 19] {
        let (z, s) = ray_box(0.00316, face, &[]);
        let base: [Interval; 12] = std::array::from_fn(|i| s * z[i]);
        let j = jl.jet(&base, &z);
        eprintln!(
            "root face {face}: quad {:.3e} margin {:?} jet {:?}",
            quadratic_upper(&s_mat, &z),
            ray_margin(&jl, &s_mat, lambda, &z, s, &t),
            j.map(|j| j
                .iter()
                .map(|x| (x.d1.mag(), x.d2.mag()))
                .collect::<Vec<_>>())
        );
        for (zw, sb) in [
            (0.0, 1e-3),
            (0.0, 1e-1),
            (0.0, 1.0),
            (0.01, 1e-2),
            (0.1, 1e-2),
            (1.0, 1e-2),
        ] {
            let d = (face / 2) as usize;
            let z: [Interval; 12] = std::array::from_fn(|i| {
                if i == d {
                    point(1.0)
                } else {
                    interval(0.3 - zw, 0.3 + zw).unwrap()
                }
            });
            let s = interval(0.0, sb).unwrap();
            let base: [Interval; 12] = std::array::from_fn(|i| s * z[i]);
            let ev = jl.jet(&base, &z).err();
            let q = quadratic_upper(&s_mat, &z);
            let m = ray_margin(&jl, &s_mat, lambda, &z, s, &t);
            eprintln!("face {face} zw {zw} s {sb}: events {ev:?} quad {q:.4e} margin {m:?}");
        }
    }
}

/// Diagnostics: the cube method's level at a smaller λ fraction (`LF=0.1 … --ignored lambda_lever`).
#[test]
#[ignore]
fn lambda_lever() {
    let o = CertifyOptions {
        sampling: None,
        lambda_fraction: std::env::var("LF")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(0.1),
        ..CertifyOptions::default()
    };
    let t = std::time::Instant::now();
    let r = crate::certify::certify(
        &model::Platform::thesis_quadrotor(),
        &model::Gains::THESIS,
        &o,
        &|_| {},
    )
    .unwrap();
    eprintln!(
        "LF {}: {:?} in {:?}",
        o.lambda_fraction,
        r.summary,
        t.elapsed()
    );
}

/// Diagnostics: how far single thin rays certify, and how narrow a face box must be at a given s
/// (`--ignored --nocapture ray_reach`).
#[test]
#[ignore]
fn ray_reach() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let jl = JetLoop::new(&w);
    let hf = hover_form(&w, lambda).unwrap();
    let t: Vec<f64> = (0..=16).map(|k| k as f64 / 16.0).collect();
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(5);
    let mut reach = Vec::new();
    for _ in 0..24 {
        let face: u8 = rand::Rng::random_range(&mut rng, 0..24);
        let d = (face / 2) as usize;
        let zc: [f64; 12] = std::array::from_fn(|i| {
            if i == d {
                if face % 2 == 1 { 1.0 } else { -1.0 }
            } else {
                rand::Rng::random_range(&mut rng, -1.0..1.0)
            }
        });
        let z: [Interval; 12] = std::array::from_fn(|i| point(zc[i]));
        let nz = zc.iter().map(|x| x * x).sum::<f64>();
        let mut s = 1e-3;
        while s < 1e3 && ray_margin(&jl, &hf, lambda, &z, interval(0.0, s).unwrap(), &t).is_some() {
            s *= 1.25;
        }
        // The widest face box around zc (all 11 free sides of width wz) that still closes at s = 0.05.
        let mut wz = 1.0;
        while wz > 1e-6 {
            let zb: [Interval; 12] = std::array::from_fn(|i| {
                if i == d {
                    z[i]
                } else {
                    interval(zc[i] - wz, zc[i] + wz).unwrap()
                }
            });
            if ray_margin(&jl, &hf, lambda, &zb, interval(0.0, 0.05).unwrap(), &t).is_some() {
                break;
            }
            wz /= 2.0;
        }
        reach.push(s * s / 1.25 / 1.25 * nz);
        eprintln!(
            "face {face}: thin ray closes to V = s²‖z‖² ≈ {:.3e}; at s = 0.05 a face box of half-width {wz:e} closes",
            s * s / 1.5625 * nz
        );
    }
    reach.sort_by(f64::total_cmp);
    eprintln!(
        "thin-ray reach in V: min {:.3e}, median {:.3e}",
        reach[0],
        reach[reach.len() / 2]
    );
}

/// Diagnostics: which free side of a face box breaks the test when widened alone
/// (`--ignored --nocapture ray_sides`).
#[test]
#[ignore]
fn ray_sides() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let jl = JetLoop::new(&w);
    let hf = hover_form(&w, lambda).unwrap();
    let t: Vec<f64> = (0..=4).map(|k| k as f64 / 4.0).collect();
    let s_b: f64 = std::env::var("SB")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.05);
    for face in 0..24u8 {
        let d = (face / 2) as usize;
        let sign = if face % 2 == 1 { 1.0 } else { -1.0 };
        let mut line = String::new();
        for k in 0..12 {
            if k == d {
                line.push_str("   -  ");
                continue;
            }
            let z: [Interval; 12] = std::array::from_fn(|i| {
                if i == d {
                    point(sign)
                } else if i == k {
                    interval(-1.0, 1.0).unwrap()
                } else {
                    point(0.0)
                }
            });
            let m = ray_margin(&jl, &hf, lambda, &z, interval(0.0, s_b).unwrap(), &t);
            line.push_str(&format!("{:6.2}", m.unwrap_or(-1.0)));
        }
        let all = ray_box(s_b, face, &[]);
        let m = ray_margin(&jl, &hf, lambda, &all.0, all.1, &t);
        eprintln!("face {face:2}: {line} | whole {:?}", m);
    }
}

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

/// Diagnostics: the Hessian tensor of h at hover by polarisation of thin-direction jets, and the
/// face bound Σ_ijk |H^i_jk| it would give (`--ignored --nocapture hessian_at_hover`).
#[test]
#[ignore]
fn hessian_at_hover() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let jl = JetLoop::new(&w);
    let hf = hover_form(&w, lambda).unwrap();
    let zero = [point(0.0); 12];
    let d2 = |u: [f64; 12]| {
        let dir: [Interval; 12] = std::array::from_fn(|i| point(u[i]));
        jl.jet(&zero, &dir).unwrap().map(|j| j.d2.mid())
    };
    let e = |j: usize| -> [f64; 12] { std::array::from_fn(|i| if i == j { 1.0 } else { 0.0 }) };
    let diag: Vec<[f64; 12]> = (0..12).map(|j| d2(e(j))).collect();
    let mut h = [[[0.0f64; 12]; 12]; 12];
    for j in 0..12 {
        for k in 0..12 {
            let v = if j == k {
                diag[j].map(|x| 2.0 * x)
            } else {
                let u: [f64; 12] = std::array::from_fn(|i| e(j)[i] + e(k)[i]);
                let m = d2(u);
                std::array::from_fn(|i| m[i] - diag[j][i] - diag[k][i])
            };
            for i in 0..12 {
                h[i][j][k] = v[i];
            }
        }
    }
    let total: f64 = h.iter().flatten().flatten().map(|x| x.abs()).sum();
    let per_i: Vec<f64> = h
        .iter()
        .map(|m| m.iter().flatten().map(|x| x.abs()).sum())
        .collect();
    eprintln!(
        "Σ|H| = {total:.3}; per component {per_i:.2?}; mu0 {}",
        hf.mu0
    );
    // Sampled max over each face of |Σ_i z_i zᵀ H^i z| (the cubic coefficient at hover).
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(9);
    for face in [0u8, 6, 12, 18] {
        let d = (face / 2) as usize;
        let mut best = 0.0f64;
        for _ in 0..20000 {
            let z: [f64; 12] = std::array::from_fn(|i| {
                if i == d {
                    -1.0
                } else {
                    rand::Rng::random_range(&mut rng, -1.0..1.0)
                }
            });
            let mut c = 0.0;
            for i in 0..12 {
                for j in 0..12 {
                    for k in 0..12 {
                        c += z[i] * z[j] * z[k] * h[i][j][k];
                    }
                }
            }
            best = best.max(c.abs());
        }
        eprintln!("face {face}: sampled max |zᵀH[z,z]| = {best:.3}");
    }
}

/// A [`HoverForm`] that makes the second-order bound useless (S = 10⁹ I, μ₀ = −10⁹: every term of
/// [`quadratic_upper`] is ≥ 10⁹ on a face box, where ‖z‖ ≥ 1), so that [`ray_margin`] is decided by
/// the first-order (mean-value) bound alone.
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
    let rs = ray_setup(&w, lambda);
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
