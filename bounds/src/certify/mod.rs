//! Certificates (issue 14): certified local exponential stability at hover and a certified region of
//! attraction of the thesis closed loop ((2.22) under (5.4)–(5.17), rotor saturation, continuous
//! time), in the Cayley chart of [`model::chart`], with a certificate file an independent checker
//! (`verify::checker`) re-verifies. See `docs/certificates.md`.
//!
//! Steps: [`lyapunov`] (the interval Jacobian at hover, P, the LES proof), [`region`] (the
//! branch-and-bound on boxes of the whitened coordinates and the bisection on c), [`certificate`]
//! (the file), [`sampling`] (the sampled level the certified one is compared with).

pub mod certificate;
pub mod imat;
pub mod lyapunov;
pub mod rays;
pub mod region;
pub mod sampling;
pub mod second_order;
pub mod test_support;
pub mod weights;
pub mod whitened;

use model::chart::ChartLoop;
use model::{Allocation, Gains, HoverController, HoverDirection, Platform, Reference};
use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde::Serialize;

use certificate::{Certificate, EquilibriumBoxFile, FORMAT, exact};
use imat::Mat;
use lyapunov::{LesFailure, LocalStability, certify_les};
use region::{Region, RegionOptions, largest_level};
use sampling::{SampledLevel, SamplingOptions, sampled_level};
use whitened::Whitened;

/// How to certify.
#[derive(Clone, Debug)]
pub struct CertifyOptions {
    /// Q = diag(q) in the Lyapunov equation (chart coordinates).
    pub q_diagonal: [f64; 12],
    /// λ = this × (2α + λ_min(Q)/λ_max(P_V)), the linear decay rate of V.
    pub lambda_fraction: f64,
    /// α = this × the slowest linear rate (shifted Lyapunov equation; 0 = plain).
    pub shift_fraction: f64,
    /// The branch-and-bound.
    pub region: RegionOptions,
    /// Search Q's block weights ([`weights::search_q`]) instead of using `q_diagonal`.
    pub search_q: bool,
    /// The sampled level to compare with (`None`: not computed).
    pub sampling: Option<SamplingOptions>,
}

impl Default for CertifyOptions {
    fn default() -> Self {
        CertifyOptions {
            q_diagonal: [1.0; 12],
            lambda_fraction: 0.5,
            shift_fraction: 0.5,
            region: RegionOptions {
                lambda: 0.0,
                // One piece: the second-order test closes nearly as far with it (c 0.173 vs 0.188
                // with two pieces on the thesis platform) at half the cost.
                t_splits: vec![0.0, 1.0],
                max_boxes: 4000,
                max_depth: 40,
                bisection_steps: 8,
                split: region::SplitRule::Sensitivity,
                second_order: true,
            },
            search_q: true,
            sampling: Some(SamplingOptions::default()),
        }
    }
}

impl CertifyOptions {
    /// A small budget (the audit's summary, debug-build tests).
    pub fn small() -> Self {
        let mut o = CertifyOptions::default();
        o.region.t_splits = vec![0.0, 0.5, 1.0];
        o.region.max_boxes = 64;
        o.region.bisection_steps = 3;
        o.search_q = false;
        o.sampling = None;
        o
    }

    /// The audit's budget: [`CertifyOptions::small`] with Q searched ([`weights::search_q`]), which
    /// is what makes a small partition close a useful level (thesis platform: c ≈ 0.1 against 1.4e-4
    /// with Q = I); about a second in release.
    pub fn audit() -> Self {
        let mut o = CertifyOptions::small();
        o.search_q = true;
        o
    }
}

/// Why there is no certificate.
#[derive(Clone, Debug, PartialEq)]
pub enum CertifyFailure {
    /// The platform has no hover direction (outside the class of Sec. 5.1).
    NotHoverable,
    /// The LES step failed.
    Les(LesFailure),
    /// No level closed within the budget.
    NoRegion,
}

impl std::fmt::Display for CertifyFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CertifyFailure::NotHoverable => {
                write!(f, "the platform has no hover direction (Sec. 5.1)")
            }
            CertifyFailure::Les(e) => write!(f, "no LES certificate: {e}"),
            CertifyFailure::NoRegion => write!(f, "no level c closed within the search budget"),
        }
    }
}

/// The certified region in words a control engineer reads (slices of {V ≤ c} through hover).
#[derive(Clone, Debug, Serialize)]
pub struct RegionSummary {
    /// c.
    pub c: f64,
    /// λ.
    pub lambda: f64,
    /// The largest attitude error at rest (e_p = v = ω = 0) inside {V ≤ c}, degrees.
    pub attitude_error_deg: f64,
    /// The largest position error at rest (v = 0, R = R_eq, ω = 0), metres.
    pub position_error_m: f64,
    /// The largest speed at hover position and attitude, m/s.
    pub speed_m_s: f64,
    /// The largest angular rate at hover, rad/s.
    pub rate_rad_s: f64,
    /// V decays at least like e^{−λt}: the state like e^{−λt/2}.
    pub state_decay_rate: f64,
    /// Boxes in the partition.
    pub boxes: usize,
    /// Boxes examined by the last successful level.
    pub boxes_examined: usize,
    /// ρ of the claim ρ² ≤ V ≤ c.
    pub inner_radius: f64,
    /// μ_LES.
    pub les_margin: f64,
    /// δ: the exact equilibrium lies in x̃ + [−δ, δ]¹² (Krawczyk), ‖x̃‖∞ = `equilibrium_offset`.
    pub equilibrium_radius: f64,
    /// ‖x̃‖∞: the distance of the Krawczyk box's centre from the chart origin.
    pub equilibrium_offset: f64,
    /// How P was chosen (Q of the Lyapunov equation), in words.
    pub p_choice: String,
    /// The sampled level ([`sampling`]) with the same P and closed loop, if computed.
    pub sampled: Option<SampledLevel>,
    /// c / sampled c.
    pub ratio: Option<f64>,
}

impl RegionSummary {
    /// "certified c … vs sampled c … (N samples, same P): ratio …", or `None` without a sampled level.
    pub fn comparison_line(&self) -> Option<String> {
        let s = self.sampled.as_ref()?;
        Some(format!(
            "certified c {:.3e} vs sampled c {:.3e} ({} samples of {{V ≤ c}}, seed {}, same P; no V̇ ≥ 0 up to it, one at {:.3e}): ratio {:.2e}",
            self.c,
            s.c,
            s.samples,
            s.seed,
            s.c_violated,
            self.c / s.c
        ))
    }
}

/// The result of [`certify`].
#[derive(Clone, Debug)]
pub struct Certified {
    /// The LES step.
    pub les: LocalStability,
    /// The region step.
    pub region: Region,
    /// The file.
    pub certificate: Certificate,
    /// In words.
    pub summary: RegionSummary,
}

/// The thesis's hover controller of `platform` with `gains`, or `None` if it has no hover direction.
pub fn controller_for(platform: &Platform, gains: &Gains) -> Option<HoverController<f64>> {
    let a = Allocation::new(platform);
    let h = HoverDirection::default_for(&a)?;
    Some(HoverController::new(platform, &a, &h, gains))
}

/// The largest ‖x_block‖ with xᵀ P x ≤ c on the slice where only the 3-block at `k` is nonzero.
fn slice_extent(p: &Mat, k: usize, c: f64) -> f64 {
    let b = Matrix3::from_fn(|i, j| p[(k + i, k + j)]);
    (c / SymmetricEigen::new(b).eigenvalues.min()).sqrt()
}

/// Certifies LES and a region of attraction for `platform` under `gains`, hovering at the origin.
pub fn certify(
    platform: &Platform,
    gains: &Gains,
    opts: &CertifyOptions,
    progress: &dyn Fn(usize),
) -> Result<Certified, CertifyFailure> {
    let controller = controller_for(platform, gains).ok_or(CertifyFailure::NotHoverable)?;
    let reference = Reference::hover_at(Vector3::zeros());
    let chart = ChartLoop::new(&controller, &reference);
    let a = ChartLoop::midpoint(
        &chart
            .jacobian_at_hover()
            .map_err(|e| CertifyFailure::Les(LesFailure::Evaluation(e.to_string())))?,
    );
    let searched = if opts.search_q {
        weights::search_q(&chart, &a, opts.shift_fraction, opts.lambda_fraction)
    } else {
        None
    };
    let (q_diag, p_choice) = match searched {
        Some((b, score)) => (
            weights::q_of_blocks(b),
            format!(
                "Q = diag({:.3} I, {:.3} I, {:.3} I, {:.3} I) (e_p, v, eta, omega blocks), searched to maximise the predicted certified volume (proxy log-volume {score:.2}); shifted Lyapunov equation",
                b[0], b[1], b[2], b[3]
            ),
        ),
        None => (
            opts.q_diagonal,
            "Q as given (q_diagonal); shifted Lyapunov equation".to_string(),
        ),
    };
    let q = Mat::from_diagonal(&nalgebra::SVector::from(q_diag));
    let alpha = opts.shift_fraction * lyapunov::slowest_rate(&a).max(0.0);
    let les = certify_les(&chart, &q, alpha).map_err(CertifyFailure::Les)?;
    let p = les.p();
    let lam_max = SymmetricEigen::new(p).eigenvalues.max();
    let mut ropts = opts.region.clone();
    ropts.lambda = opts.lambda_fraction * (2.0 * alpha + q.diagonal().min() / lam_max);
    let w = Whitened {
        chart: &chart,
        lt: les.l.transpose(),
    };
    let lam_min = SymmetricEigen::new(p).eigenvalues.min();
    let region =
        largest_level(&w, lam_min * 1e-4, &ropts, progress).ok_or(CertifyFailure::NoRegion)?;
    let summary = RegionSummary {
        c: region.c,
        lambda: ropts.lambda,
        attitude_error_deg: (2.0 * slice_extent(&p, 6, region.c).atan()).to_degrees(),
        position_error_m: slice_extent(&p, 0, region.c),
        speed_m_s: slice_extent(&p, 3, region.c),
        rate_rad_s: slice_extent(&p, 9, region.c),
        state_decay_rate: ropts.lambda / 2.0,
        boxes: region.leaves.len(),
        boxes_examined: region.boxes_examined,
        inner_radius: region.inner_radius,
        les_margin: les.margin,
        equilibrium_radius: les.equilibrium.test.radius,
        equilibrium_offset: les.equilibrium.centre_offset,
        p_choice,
        sampled: None,
        ratio: None,
    };
    let mut summary = summary;
    if let Some(so) = &opts.sampling {
        let sl = sampled_level(&w, region.c, so);
        summary.ratio = Some(region.c / sl.c);
        summary.sampled = Some(sl);
    }
    let certificate = build_certificate(
        platform,
        gains,
        &chart,
        &les,
        &region,
        &ropts,
        &summary.p_choice,
    );
    Ok(Certified {
        les,
        region,
        certificate,
        summary,
    })
}

fn strings3(v: &Vector3<f64>) -> [String; 3] {
    [exact(v.x), exact(v.y), exact(v.z)]
}

fn build_certificate(
    platform: &Platform,
    gains: &Gains,
    chart: &ChartLoop,
    les: &LocalStability,
    region: &Region,
    ropts: &RegionOptions,
    p_choice: &str,
) -> Certificate {
    let mat = |m: &Mat| -> Vec<Vec<String>> {
        (0..12)
            .map(|i| (0..12).map(|j| exact(m[(i, j)])).collect())
            .collect()
    };
    Certificate {
        format: FORMAT.into(),
        tool_version: env!("CARGO_PKG_VERSION").into(),
        coordinates: "x = (e_p, v, eta, omega) in R^12 around hover at the constant reference: e_p = p - p_r, \
            v, omega as in (2.22), R = R_eq * cay(eta), cay(eta) = I + 2/(1+|eta|^2) (S(eta) + S(eta)^2) \
            (Cayley / Gibbs chart, eta = tan(theta/2) n); R_eq = R_d at rest at p_r; y = L^T x"
            .into(),
        claim: "V(x) = |L^T x|^2 satisfies dV/dt <= -lambda V for the closed loop (2.22) under (5.4)-(5.17) \
            with rotor saturation (continuous time) on { inner_radius^2 <= V <= c }; hence { V <= c } is \
            forward invariant and V decays at least like exp(-lambda t) until V <= inner_radius^2; \
            the exact equilibrium x* of the closed loop exists and is unique in equilibrium_box, and the \
            Jacobian A at every point of that box satisfies A^T P + P A < 0 with P = L L^T (LES of x*)"
            .into(),
        platform_toml: platform.to_toml(),
        gains: [exact(gains.kp), exact(gains.kv), exact(gains.kr), exact(gains.kw)],
        reference_position: strings3(&chart.reference.position),
        reference_heading: strings3(&chart.reference.heading),
        equilibrium_attitude: std::array::from_fn(|i| std::array::from_fn(|j| exact(chart.r_eq[(i, j)]))),
        equilibrium_box: EquilibriumBoxFile {
            lower: les.equilibrium.lower.iter().map(|x| exact(*x)).collect(),
            upper: les.equilibrium.upper.iter().map(|x| exact(*x)).collect(),
        },
        lyapunov_factor: mat(&les.l),
        p_rounded: mat(&les.p()),
        q_diagonal: les.q.diagonal().iter().map(|x| exact(*x)).collect(),
        p_choice: p_choice.into(),
        les_margin: exact(les.margin),
        lambda: exact(ropts.lambda),
        c: exact(region.c),
        inner_radius: exact(region.inner_radius),
        root_half_width: exact(region.root_half_width),
        t_splits: ropts.t_splits.iter().map(|x| exact(*x)).collect(),
        boxes: region.leaves.clone(),
        search: ropts.clone(),
        content_hash: String::new(),
    }
    .seal()
}

#[cfg(test)]
mod tests;
