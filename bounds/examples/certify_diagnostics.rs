//! Diagnostics of the certifier (they print; they check nothing — the checks are the tests):
//! `cargo run --release -p bounds --example certify_diagnostics -- NAME`, NAME one of
//! region | q-search | rays | probe-rays | ray-reach | ray-sides | hessian-at-hover. Moved here from `#[ignore]`d tests (issue 16: tests that only print become examples).
//! The numbers of `hoverproof certify` itself (the default budget, the sampled level, the ratio, a
//! smaller λ fraction) are the CLI's: `hoverproof certify [--lambda-fraction F]`.

use bounds::certify::imat::Mat;
use bounds::certify::lyapunov::{self, certify_les};
use bounds::certify::rays::*;
use bounds::certify::region::{self, RegionOptions};
use bounds::certify::test_support::thesis_setup;
use bounds::certify::whitened::Whitened;
use bounds::certify::{CertifyOptions, certify, sampling};
use inari::Interval;
use model::chart::ChartLoop;
use model::interval::{interval, point};
use model::{Gains, HoverController, Platform, Reference};
use nalgebra::Vector3;

fn main() {
    match std::env::args().nth(1).as_deref() {
        Some("region") => diagnose_region(),
        Some("q-search") => diagnose_q_search(),
        Some("rays") => diagnose_rays(),
        Some("probe-rays") => probe_rays(),
        Some("ray-reach") => ray_reach(),
        Some("ray-sides") => ray_sides(),
        Some("hessian-at-hover") => hessian_at_hover(),
        other => {
            eprintln!(
                "certify_diagnostics: unknown or missing NAME {other:?}; one of region | q-search | rays | probe-rays | ray-reach | ray-sides | hessian-at-hover"
            );
            std::process::exit(2);
        }
    }
}

/// Diagnostics of the region step (not a check): .
fn diagnose_region() {
    use inari::Interval;
    use nalgebra::SymmetricEigen;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let controller = HoverController::thesis();
    let chart = ChartLoop::new(&controller, &Reference::hover_at(Vector3::zeros()));
    let a = ChartLoop::midpoint(&chart.jacobian_at_hover().unwrap());
    let alpha = 0.5 * lyapunov::slowest_rate(&a);
    let les = certify_les(&chart, &Mat::identity(), alpha).unwrap();
    let w = Whitened {
        chart: &chart,
        lt: les.l.transpose(),
    };
    let pt = |z: &nalgebra::SVector<f64, 12>| {
        let d = w
            .dh_enclosure(&std::array::from_fn(|i| model::interval::point(z[i])))
            .unwrap();
        Mat::from_fn(|i, j| d[i][j].mid())
    };
    let n = pt(&nalgebra::SVector::zeros());
    let mu0 = -SymmetricEigen::new(n + n.transpose()).eigenvalues.max();
    eprintln!(
        "alpha {alpha} mu0 {mu0} eig P {:?}",
        SymmetricEigen::new(les.p()).eigenvalues
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for k in 0..8 {
        let c = 1e-7 * 10f64.powi(k);
        let r = c.sqrt();
        let (mut en, mut g) = (0.0f64, f64::NEG_INFINITY);
        for s in 0..400 {
            let gv = nalgebra::SVector::<f64, 12>::from_fn(|_, _| StandardNormal.sample(&mut rng));
            let y = gv.normalize() * r;
            if s < 40 {
                en = en.max((pt(&(y * 0.999)) - n).norm()); // Frobenius ≥ spectral
            }
            g = g.max(2.0 * y.dot(&w.h(&y)) / y.norm_squared());
        }
        let cube = [model::interval::interval(-r, r).unwrap(); 12];
        let iv = w.dh_enclosure(&cube);
        let (rad, off) = match iv {
            Ok(d) => {
                let mid = Mat::from_fn(|i, j| d[i][j].mid());
                let rad = Mat::from_fn(|i, j| d[i][j].rad());
                (rad.norm(), (mid - n).norm())
            }
            Err(e) => (f64::NAN, {
                eprintln!("  {e}");
                f64::NAN
            }),
        };
        // Variant (d): Df over the ellipsoid's bounding box in x, whitened by thin products (mid-rad).
        let pinv = les.p().try_inverse().unwrap();
        let lt = les.l.transpose();
        let ltinv = lt.try_inverse().unwrap();
        let xb: [Interval; 12] = std::array::from_fn(|i| {
            let e = r * pinv[(i, i)].sqrt();
            model::interval::interval(-e, e).unwrap()
        });
        let xc: [Interval; 12] = std::array::from_fn(|i| {
            let e = r * (0..12).map(|j| ltinv[(i, j)].abs()).sum::<f64>();
            model::interval::interval(-e, e).unwrap()
        });
        for (name, xbox) in [("ellipsoid box", xb), ("cube image", xc)] {
            match chart.jacobian_enclosure(&xbox) {
                Ok((_, df)) => {
                    let radx = Mat::from_fn(|i, j| df[i][j].rad());
                    let rad = lt.abs() * radx * ltinv.abs();
                    let perron = SymmetricEigen::new((rad + rad.transpose()) * 0.5)
                        .eigenvalues
                        .max();
                    eprintln!(
                        "    x-{name}: |rad Dh|_F {:.3e} (spectral of sym |rad| {:.3e}); |rad Df|_F {:.3e}",
                        rad.norm(),
                        perron,
                        radx.norm()
                    );
                }
                Err(e) => eprintln!("    x-{name}: {e}"),
            }
        }
        eprintln!(
            "c {c:.1e} r {r:.2e}: sampled max|Dh(z)-N|_F {en:.3e}, sampled max Vdot/|y|^2 {g:.3e} ; interval cube: |rad|_F {rad:.3e} |mid-N|_F {off:.3e}"
        );
    }
}

/// Diagnostics: the searched Q against Q = I at a moderate budget .
fn diagnose_q_search() {
    let split = [region::SplitRule::Widest, region::SplitRule::Sensitivity];
    for (search, split) in [(false, split[0]), (true, split[0]), (true, split[1])] {
        let mut o = CertifyOptions {
            search_q: search,
            ..CertifyOptions::default()
        };
        o.region.split = split;
        o.sampling = Some(sampling::SamplingOptions {
            samples: 20_000,
            seed: 1,
            bisection_steps: 6,
        });
        o.region.max_boxes = std::env::var("HP_BOXES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(300);
        o.region.bisection_steps = 4;
        let t = std::time::Instant::now();
        let r =
            certify(&Platform::thesis_quadrotor(), &Gains::THESIS, &o, &|_| {}).expect("certified");
        eprintln!(
            "search {search}: {:?} in {:?}\n  {}",
            r.summary,
            t.elapsed(),
            r.summary.comparison_line().unwrap()
        );
    }
}

/// Diagnostics (not a check): .
fn diagnose_rays() {
    let (chart, lt, lambda) = thesis_setup([1.0, 7.499, 1000.0, 133.35]);
    let w = Whitened { chart: &chart, lt };
    let rs = RaySetup::new(&w, lambda).unwrap();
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

/// Diagnostics: the two bounds on single ray boxes .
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

/// Diagnostics: how far single thin rays certify, and how narrow a face box must be at a given s
/// .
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
/// .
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

/// Diagnostics: the Hessian tensor of h at hover by polarisation of thin-direction jets, and the
/// face bound Σ_ijk |H^i_jk| it would give .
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
    // zᵀH[z, z] = Σ_ijk z_i z_j z_k H^i_jk, the cubic coefficient of V̇ at hover along z.
    let cubic = |z: &[f64; 12]| -> f64 {
        let mut c = 0.0;
        for i in 0..12 {
            for j in 0..12 {
                for k in 0..12 {
                    c += z[i] * z[j] * z[k] * h[i][j][k];
                }
            }
        }
        c
    };
    // The ball form: on ‖y‖ = r, V̇ ≈ −mu0 r² + yᵀH[y,y]; |yᵀH[y,y]| ≤ κ r³ with
    // κ = √(Σ_i ρ(|H^i|)²) (Cauchy–Schwarz over i, ρ of the entrywise |·| per slice).
    {
        use nalgebra::{SMatrix, SymmetricEigen};
        let rho: Vec<f64> = h
            .iter()
            .map(|m| {
                let a = SMatrix::<f64, 12, 12>::from_fn(|j, k| m[j][k].abs());
                SymmetricEigen::new(a).eigenvalues.max()
            })
            .collect();
        let kappa = rho.iter().map(|r| r * r).sum::<f64>().sqrt();
        let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(5);
        let mut best = 0.0f64;
        for _ in 0..200000 {
            let g: [f64; 12] = std::array::from_fn(|_| {
                rand_distr::Distribution::<f64>::sample(&rand_distr::StandardNormal, &mut rng)
            });
            let nrm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
            let z = g.map(|x| x / nrm);
            best = best.max(cubic(&z).abs());
        }
        let r_k = (hf.mu0 - lambda) / kappa;
        let r_s = (hf.mu0 - lambda) / best;
        eprintln!(
            "ball: mu0 {:.4} λ {lambda:.4}; ρ per slice {rho:.2?}; κ {kappa:.3} → r {r_k:.3} (c {:.3}); sampled sphere max {best:.3} → r {r_s:.3} (c {:.3})",
            hf.mu0,
            r_k * r_k,
            r_s * r_s
        );
    }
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
            best = best.max(cubic(&z).abs());
        }
        eprintln!("face {face}: sampled max |zᵀH[z,z]| = {best:.3}");
    }
}
