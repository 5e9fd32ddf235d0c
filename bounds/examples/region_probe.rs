//! Diagnostic (not a test): what limits the certified level c? `cargo run --release -p bounds --example region_probe -- MAX_BOXES`
use bounds::certify::imat::Mat;
use bounds::certify::whitened::Whitened;
use bounds::certify::{CertifyOptions, certify, controller_for};
use model::chart::ChartLoop;
use model::interval::point;
use model::{Gains, Platform, Reference};
use nalgebra::{SVector, SymmetricEigen, Vector3};
use rand::{Rng, SeedableRng};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let max_boxes: usize = args.get(1).map(|s| s.parse().unwrap()).unwrap_or(4000);
    let mut o = CertifyOptions::default();
    o.region.max_boxes = max_boxes;
    o.region.second_order = args.get(2).is_some_and(|a| a == "second");
    if let Ok(q) = std::env::var("Q_BLOCKS") {
        let b: Vec<f64> = q.split(',').map(|x| x.parse().unwrap()).collect();
        o.search_q = false;
        o.q_diagonal = bounds::certify::weights::q_of_blocks([b[0], b[1], b[2], b[3]]);
    }
    if let Some(t) = args.get(3) {
        let k: usize = t.parse().unwrap();
        o.region.t_splits = (0..=k).map(|i| i as f64 / k as f64).collect();
    }
    o.sampling = None;
    let t = Instant::now();
    let platform = Platform::thesis_quadrotor();
    let cert = certify(&platform, &Gains::THESIS, &o, &|_| {}).unwrap();
    let s = &cert.summary;
    println!(
        "max_boxes {max_boxes}: c {:.3e} λ {:.3e} boxes {} examined {} att {:.4}° pos {:.4} m, {:.1} s",
        s.c,
        s.lambda,
        s.boxes,
        s.boxes_examined,
        s.attitude_error_deg,
        s.position_error_m,
        t.elapsed().as_secs_f64()
    );
    if std::env::var("DIAGNOSE").is_err() {
        return;
    }
    let controller = controller_for(&platform, &Gains::THESIS).unwrap();
    let reference = Reference::hover_at(Vector3::zeros());
    let chart = ChartLoop::new(&controller, &reference);
    let w = Whitened {
        chart: &chart,
        lt: cert.les.l.transpose(),
    };
    // PROBE_LAMBDA overrides λ of the point-wise tests (0: the sampled level's criterion V̇ < 0).
    let lam = std::env::var("PROBE_LAMBDA").map_or(s.lambda, |v| v.parse().unwrap());
    let rays: usize = std::env::var("RAYS").map_or(40, |v| v.parse().unwrap());
    // Point-wise tests along random rays: r_mat = largest r where the exact mean-value matrix
    // M(ru) + M(ru)ᵀ + λI ≺ 0 (the matrix test with infinitely small boxes), r_quad = largest r where
    // V̇ + λV < 0 (what a direction-aware test could reach).
    let dh = |y: &SVector<f64, 12>| -> Mat {
        let b: [inari::Interval; 12] = std::array::from_fn(|i| point(y[i]));
        let m = w.dh_enclosure(&b).unwrap();
        Mat::from_fn(|i, j| m[i][j].mid())
    };
    let mean_m = |y: &SVector<f64, 12>| -> Mat {
        let k = 8;
        let mut acc = Mat::zeros();
        for q in 0..k {
            let t = (q as f64 + 0.5) / k as f64;
            acc += dh(&(y * t));
        }
        acc / k as f64
    };
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let rc = s.c.sqrt();
    let mut worst_mat = f64::INFINITY;
    let mut worst_quad = f64::INFINITY;
    for ray in 0..rays {
        let u = SVector::<f64, 12>::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
        let (mut r_mat, mut r_quad) = (0.0, 0.0);
        let (mut mat_ok, mut quad_ok) = (true, true);
        let mut r = rc;
        while r < rc * 1e4 && (mat_ok || quad_ok) {
            let y = u * r;
            if mat_ok {
                let m = mean_m(&y);
                let sym = m + m.transpose() + Mat::identity() * lam;
                if SymmetricEigen::new(sym).eigenvalues.max() < 0.0 {
                    r_mat = r
                } else {
                    mat_ok = false
                }
            }
            if quad_ok {
                let vdot = 2.0 * y.dot(&w.h(&y)) + lam * y.norm_squared();
                if vdot < 0.0 {
                    r_quad = r
                } else {
                    quad_ok = false
                }
            }
            r *= 1.25;
        }
        worst_mat = f64::min(worst_mat, r_mat);
        worst_quad = f64::min(worst_quad, r_quad);
        if ray < 8 {
            println!(
                "ray {ray}: r_cert {rc:.3e}  pointwise matrix test to {:.3e} (×{:.1})  V̇+λV<0 to {:.3e} (×{:.1})",
                r_mat,
                r_mat / rc,
                r_quad,
                r_quad / rc
            );
        }
    }
    println!(
        "over {rays} rays (λ {lam:.3e}): worst matrix r {:.3e} (c {:.3e}), worst quadratic r {:.3e} (c {:.3e})",
        worst_mat,
        worst_mat * worst_mat,
        worst_quad,
        worst_quad * worst_quad
    );

    // The asymptotic best of a second-order centred form: M_Y ⊂ A ± ½ Σ_k |H_·,·,k(0)| r (H by central
    // differences of Dh at 0), tested by the certifier's own definiteness test.
    let a0 = dh(&SVector::zeros());
    let eps = 1e-5;
    let hk: Vec<Mat> = (0..12)
        .map(|k| {
            let mut e = SVector::<f64, 12>::zeros();
            e[k] = eps;
            (dh(&e) - dh(&(-e))) / (2.0 * eps)
        })
        .collect();
    let habs = hk.iter().fold(Mat::zeros(), |acc, h| acc + h.abs());
    let mut r = rc;
    let mut last_ok = 0.0;
    while r < rc * 1e4 {
        let s_int: model::chart::IntervalMatrix = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let m = a0[(i, j)] + a0[(j, i)] + if i == j { lam } else { 0.0 };
                let rad = 0.5 * (habs[(i, j)] + habs[(j, i)]) * r;
                model::interval::interval(m - rad, m + rad).unwrap()
            })
        });
        if bounds::certify::imat::negative_definite_margin(&s_int).is_some() {
            last_ok = r
        } else {
            break;
        }
        r *= 1.1;
    }
    println!(
        "second-order centred form (asymptotic): matrix test closes on the cube of half-width {last_ok:.3e} (×{:.1} of r_cert; c ≈ {:.3e}, ×{:.1})",
        last_ok / rc,
        last_ok * last_ok,
        last_ok * last_ok / s.c
    );

    // Where does the enclosure lose? The box of half-width a·r_cert (whitened), at a few scales.
    for scale in [1.0f64, 4.0, 16.0] {
        let a = rc * scale;
        let ybox: [inari::Interval; 12] =
            std::array::from_fn(|_| model::interval::interval(-a, a).unwrap());
        let enc = w.dh_enclosure(&ybox).unwrap();
        // Sampled range of Dh(y) over the box.
        let mut lo = Mat::from_element(f64::INFINITY);
        let mut hi = Mat::from_element(f64::NEG_INFINITY);
        let mut worst_eig = f64::NEG_INFINITY;
        for _ in 0..2000 {
            let y = SVector::<f64, 12>::from_fn(|_, _| rng.random_range(-a..a));
            let d = dh(&y);
            lo = lo.zip_map(&d, f64::min);
            hi = hi.zip_map(&d, f64::max);
            let sym = d + d.transpose() + Mat::identity() * lam;
            worst_eig = worst_eig.max(SymmetricEigen::new(sym).eigenvalues.max());
        }
        let enc_w = Mat::from_fn(|i, j| enc[i][j].wid());
        let smp_w = hi - lo;
        let ratio_sum = enc_w.sum() / smp_w.sum();
        let ratio_max = enc_w.max() / smp_w.max();
        // x-box from y-box (hull of the parallelepiped) vs the x extents of the samples.
        let yv = SVector::<model::interval::Iv, 12>::from_fn(|i, _| {
            model::interval::Iv::constant(ybox[i])
        });
        let xv = bounds::certify::whitened::x_of_y(&w.lt, &yv);
        let linv = w.lt.try_inverse().unwrap();
        let xtrue: Vec<f64> = (0..12)
            .map(|i| (0..12).map(|j| linv[(i, j)].abs() * a).sum())
            .collect();
        let xw: Vec<String> = (0..12)
            .map(|i| format!("{:.2}", xv[i].re.wid() / (2.0 * xtrue[i])))
            .collect();
        // The enclosure of Df in x over the x-hull vs the whitened Dh.
        let xb: [inari::Interval; 12] = std::array::from_fn(|i| xv[i].re);
        let (_, dfx) = chart.jacobian_enclosure(&xb).unwrap();
        let dfx_w: f64 = dfx.iter().flatten().map(|v| v.wid()).sum();
        let mut dlo = Mat::from_element(f64::INFINITY);
        let mut dhi = Mat::from_element(f64::NEG_INFINITY);
        for _ in 0..2000 {
            let x = SVector::<f64, 12>::from_fn(|i, _| rng.random_range(xb[i].inf()..xb[i].sup()));
            let bx: [inari::Interval; 12] = std::array::from_fn(|i| point(x[i]));
            let (_, d) = chart.jacobian_enclosure(&bx).unwrap();
            let d = Mat::from_fn(|i, j| d[i][j].mid());
            dlo = dlo.zip_map(&d, f64::min);
            dhi = dhi.zip_map(&d, f64::max);
        }
        println!(
            "box ×{scale}: Dh enclosure width / sampled width: sum {ratio_sum:.1}, max {ratio_max:.1}; sampled worst eig(M+Mᵀ+λ) {worst_eig:.3e}; x-hull / true x-extent {:?}; Df(x-hull) width / sampled {:.1}",
            xw,
            dfx_w / (dhi - dlo).sum()
        );
    }
}
