use super::*;
use crate::certify::lyapunov::{certify_les, slowest_rate};
use crate::certify::region::RegionOptions;
use crate::certify::{CertifyOptions, weights};
use model::chart::ChartLoop;
use model::{HoverController, Reference};
use nalgebra::{SymmetricEigen, Vector3};

fn thesis_setup(q_blocks: [f64; 4]) -> (ChartLoop, Mat, f64) {
    let c = HoverController::thesis();
    let chart = ChartLoop::new(&c, &Reference::hover_at(Vector3::zeros()));
    let a = ChartLoop::midpoint(&chart.jacobian_at_hover().unwrap());
    let o = CertifyOptions::default();
    let q = Mat::from_diagonal(&SVector::from(weights::q_of_blocks(q_blocks)));
    let alpha = o.shift_fraction * slowest_rate(&a).max(0.0);
    let les = certify_les(&chart, &q, alpha).unwrap();
    let p = les.p();
    let lam_max = SymmetricEigen::new(p).eigenvalues.max();
    let lambda = o.lambda_fraction * (2.0 * alpha + q.diagonal().min() / lam_max);
    (chart, les.l.transpose(), lambda)
}

/// Diagnostics (not a check): `cargo test --release -p bounds --lib rays::tests::diagnose -- --ignored --nocapture`.
#[test]
#[ignore]
fn diagnose_rays() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let rs = RaySetup {
        w: &w,
        jl: JetLoop::new(&w),
        hf: hover_form(&w, lambda).unwrap(),
        h0: crate::certify::region::residual_norm(&w).unwrap(),
    };
    let mut opts = RegionOptions {
        lambda,
        t_splits: vec![0.0, 0.25, 0.5, 0.75, 1.0],
        max_boxes: 20000,
        max_depth: 60,
        bisection_steps: 0,
        split: Default::default(),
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
    let mut o = CertifyOptions::default();
    o.sampling = None;
    o.lambda_fraction = std::env::var("LF")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.1);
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
