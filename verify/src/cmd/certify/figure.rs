//! Issue 14 §7: `certify --out DIR` draws certified_region.svg — 2-D slices through hover of the
//! certified set {V ≤ c} (the ellipse V restricted to the slice, drawn from P = LLᵀ and c) over
//! seeded Monte-Carlo initial conditions on the same slices, each flown by the model's simulator
//! (`Simulator::run_from`, as `simulate --monte-carlo` flies them) and marked converged or not.
//!
//! Slices (every other chart coordinate at hover, i.e. at rest at p_r with R = R_eq):
//! * attitude: the rotation vector θn̂ = (a, b, 0) about R_eq's first two axes, in degrees
//!   (R = R_eq exp(S(θn̂)); in the chart η = tan(θ/2) n̂, so the ellipse of the η-plane is drawn
//!   through that exact map);
//! * position: e_p = (a, b, 0) in metres.
//!
//! Each slice has a wide panel (where the simulator's outcomes change) and a zoomed one at the scale
//! of the certified set (1.6 × its extent), both with the same axes units: the certified set is
//! drawn to scale in both, invisible in the wide one today.

use std::path::Path;

use model::State;
use model::simulation::Simulator;
use model::so3::exp_so3;
use nalgebra::{Matrix2, Vector3};
use plotters::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use super::flight::CertifiedSet;
use crate::cmd::CliError;
use crate::cmd::simulate::monte_carlo::{
    CONVERGED_ANGULAR_SPEED, CONVERGED_POSITION_ERROR, CONVERGED_PSI,
};

/// The file name.
pub const FILE: &str = "certified_region.svg";

/// A run converges when it ends within the `simulate --monte-carlo` tolerances (‖e_p‖ ≤ 0.05 m,
/// Ψ ≤ 10⁻³, ‖ω‖ ≤ 0.05 rad/s), did not diverge, *and* V = ‖Lᵀx‖² fell by this factor: at the
/// scale of the certified set the absolute tolerances already hold at t = 0. (A start inside the
/// certified set meets it after ln(100)/λ ≈ 26 s at the thesis's λ = 0.177 /s.)
pub const RELATIVE_DECAY: f64 = 1e-2;

/// Which slice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SliceKind {
    Attitude,
    Position,
}

impl SliceKind {
    /// The chart coordinates the slice spans.
    fn chart_axes(self) -> (usize, usize) {
        match self {
            SliceKind::Attitude => (6, 7),
            SliceKind::Position => (0, 1),
        }
    }

    fn labels(self) -> (&'static str, &'static str) {
        match self {
            SliceKind::Attitude => ("θn̂ · x_eq [deg]", "θn̂ · y_eq [deg]"),
            SliceKind::Position => ("e_p,x [m]", "e_p,y [m]"),
        }
    }

    /// The wide panel's half-width; the attitude starts are drawn in the disc of 175° (η = tan(θ/2)
    /// is the chart, valid for θ < 180°).
    fn wide_half_width(self) -> f64 {
        match self {
            SliceKind::Attitude => 180.0,
            SliceKind::Position => 10.0,
        }
    }

    /// The state at slice point (a, b).
    fn state(self, set: &CertifiedSet, a: f64, b: f64) -> State<f64> {
        match self {
            SliceKind::Attitude => State::at_rest(
                set.reference.position,
                set.r_eq * exp_so3(&(Vector3::new(a, b, 0.0) * 1f64.to_radians())),
            ),
            SliceKind::Position => {
                State::at_rest(set.reference.position + Vector3::new(a, b, 0.0), set.r_eq)
            }
        }
    }

    /// The chart plane point (x_i, x_j) → the slice's plot coordinates (exact map).
    fn plot_of_chart(self, u: f64, w: f64) -> (f64, f64) {
        match self {
            SliceKind::Attitude => {
                let n = (u * u + w * w).sqrt();
                if n == 0.0 {
                    (0.0, 0.0)
                } else {
                    let theta = 2.0 * n.atan().to_degrees();
                    (theta * u / n, theta * w / n)
                }
            }
            SliceKind::Position => (u, w),
        }
    }
}

/// One Monte-Carlo start and its outcome.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Start {
    pub a: f64,
    pub b: f64,
    /// V(x(0)) ≤ c.
    pub certified: bool,
    pub converged: bool,
    pub diverged: bool,
}

/// One panel.
#[derive(Clone, Debug, Serialize)]
pub struct Panel {
    pub slice: SliceKind,
    pub zoomed: bool,
    /// Half-widths of the panel in plot units.
    pub half_width: (f64, f64),
    pub starts: Vec<Start>,
}

impl Panel {
    /// (samples, converged, inside the certified set, inside and converged).
    pub fn counts(&self) -> (usize, usize, usize, usize) {
        let s = &self.starts;
        (
            s.len(),
            s.iter().filter(|x| x.converged).count(),
            s.iter().filter(|x| x.certified).count(),
            s.iter().filter(|x| x.certified && x.converged).count(),
        )
    }
}

/// The boundary of {V ≤ c} on the slice, in plot coordinates (from P's 2×2 block and c).
pub fn ellipse(set: &CertifiedSet, slice: SliceKind, points: usize) -> Vec<(f64, f64)> {
    let p = set.lt.transpose() * set.lt;
    let (i, j) = slice.chart_axes();
    let p2 = Matrix2::new(p[(i, i)], p[(i, j)], p[(j, i)], p[(j, j)]);
    let e = p2.symmetric_eigen();
    (0..=points)
        .map(|k| {
            let t = std::f64::consts::TAU * k as f64 / points as f64;
            let q = e.eigenvectors.column(0) * ((set.c / e.eigenvalues[0]).sqrt() * t.cos())
                + e.eigenvectors.column(1) * ((set.c / e.eigenvalues[1]).sqrt() * t.sin());
            slice.plot_of_chart(q[0], q[1])
        })
        .collect()
}

/// The panel's half-widths: the wide span, or 1.6 × the certified set's extent on each axis.
fn half_widths(set: &CertifiedSet, slice: SliceKind, zoomed: bool) -> (f64, f64) {
    if !zoomed {
        let w = slice.wide_half_width();
        return (w, w);
    }
    let pts = ellipse(set, slice, 720);
    let ext = |f: fn(&(f64, f64)) -> f64| pts.iter().map(f).fold(0.0f64, |m, v| m.max(v.abs()));
    (1.6 * ext(|p| p.0), 1.6 * ext(|p| p.1))
}

/// Flies one start: converged (tolerances and relative shrink) and diverged.
fn outcome(sim: &Simulator, set: &CertifiedSet, s0: &State<f64>) -> (bool, bool) {
    let x0 = set.chart_of(&s0.p, &s0.v, &s0.r, &s0.omega);
    let mut last = x0;
    let summary = sim.run_from(s0, |row| last = set.chart_of_row(row));
    let f = &summary.final_errors;
    let diverged = summary.diverged_at.is_some();
    let converged = !diverged
        && f.position_error <= CONVERGED_POSITION_ERROR
        && f.psi <= CONVERGED_PSI
        && f.angular_speed <= CONVERGED_ANGULAR_SPEED
        && set.v(&last) <= RELATIVE_DECAY * set.v(&x0);
    (converged, diverged)
}

/// The panel of `slice` with `n` seeded starts uniform in its square (the attitude wide panel: in
/// the disc of 175°), flown in parallel; deterministic for a seed whatever the thread count.
pub fn panel(
    sim: &Simulator,
    set: &CertifiedSet,
    slice: SliceKind,
    zoomed: bool,
    n: usize,
    seed: u64,
    progress: &indicatif::ProgressBar,
) -> Panel {
    let half_width = half_widths(set, slice, zoomed);
    let stream = (slice as u64) * 2 + u64::from(zoomed);
    let starts = (0..n)
        .into_par_iter()
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed ^ (stream << 56));
            rng.set_stream(i as u64);
            let (a, b) = loop {
                let a = rng.random_range(-half_width.0..=half_width.0);
                let b = rng.random_range(-half_width.1..=half_width.1);
                if zoomed || slice == SliceKind::Position || a.hypot(b) <= 175.0 {
                    break (a, b);
                }
            };
            let s0 = slice.state(set, a, b);
            let x0 = set.chart_of(&s0.p, &s0.v, &s0.r, &s0.omega);
            let (converged, diverged) = outcome(sim, set, &s0);
            progress.inc(1);
            Start {
                a,
                b,
                certified: set.v(&x0) <= set.c,
                converged,
                diverged,
            }
        })
        .collect();
    Panel {
        slice,
        zoomed,
        half_width,
        starts,
    }
}

/// The four panels (attitude and position, wide and zoomed), `n` starts each.
pub fn panels(
    sim: &Simulator,
    set: &CertifiedSet,
    n: usize,
    seed: u64,
    progress: &indicatif::ProgressBar,
) -> Vec<Panel> {
    [SliceKind::Attitude, SliceKind::Position]
        .into_iter()
        .flat_map(|s| [false, true].map(|z| (s, z)))
        .map(|(s, z)| panel(sim, set, s, z, n, seed, progress))
        .collect()
}

/// Draws the figure to `path` (written atomically).
pub fn write(
    path: &Path,
    set: &CertifiedSet,
    panels: &[Panel],
    duration: f64,
) -> Result<(), CliError> {
    let mut svg = String::new();
    draw(&mut svg, set, panels, duration).map_err(|e| CliError::Io {
        path: path.display().to_string(),
        message: format!("drawing failed: {e}"),
    })?;
    crate::cmd::output::write_atomic(path, svg.as_bytes())
}

fn draw(
    svg: &mut String,
    set: &CertifiedSet,
    panels: &[Panel],
    duration: f64,
) -> Result<(), Box<dyn std::error::Error>> {
    let root = SVGBackend::with_string(svg, (1200, 1060)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(
        &format!(
            "Certified region of attraction {{V ≤ c}}, c = {:.3e} (drawn to scale) over Monte-Carlo outcomes of the simulator ({duration} s, 500 Hz)",
            set.c
        ),
        ("sans-serif", 18),
    )?;
    let (legend, body) = root.split_vertically(30);
    legend.draw(&Text::new(
        "green: converged · red: not converged (diverged, or not within 0.05 m / Ψ 1e-3 / 0.05 rad/s, or V not down 100×) · black: boundary of the certified set on the slice (exact, from P and c)",
        (12, 8),
        ("sans-serif", 13),
    ))?;
    let areas = body.split_evenly((2, 2));
    for (area, p) in areas.iter().zip(panels) {
        draw_panel(area, set, p)?;
    }
    root.present()?;
    Ok(())
}

/// A tick label: 0 at the centre (not a rounding residue), fixed notation on the wide spans,
/// scientific on the zoomed ones.
fn tick(v: f64, half_width: f64) -> String {
    if v.abs() <= 1e-9 * half_width {
        "0".into()
    } else if half_width >= 1.0 {
        format!("{v:.0}")
    } else {
        format!("{v:.1e}")
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    set: &CertifiedSet,
    p: &Panel,
) -> Result<(), Box<dyn std::error::Error>>
where
    DB::ErrorType: 'static,
{
    let (n, conv, inside, inside_conv) = p.counts();
    let what = match p.slice {
        SliceKind::Attitude => "attitude error at rest",
        SliceKind::Position => "position error at rest",
    };
    let caption = if p.zoomed {
        format!(
            "{what}, zoomed to the certified set: {inside_conv}/{inside} certified starts converge ({conv}/{n} in all)"
        )
    } else {
        format!(
            "{what}: {conv}/{n} converge; the certified set (to scale) is the dot at the centre"
        )
    };
    let (hx, hy) = p.half_width;
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 13))
        .margin(10)
        .margin_right(28)
        .x_label_area_size(38)
        .y_label_area_size(70)
        .build_cartesian_2d(-hx..hx, -hy..hy)?;
    let (xd, yd) = p.slice.labels();
    chart
        .configure_mesh()
        .x_desc(xd)
        .y_desc(yd)
        .x_label_formatter(&|v| tick(*v, hx))
        .y_label_formatter(&|v| tick(*v, hy))
        .x_labels(5)
        .y_labels(5)
        .draw()?;
    let (good, bad) = (RGBColor(44, 160, 44), RGBColor(214, 39, 40));
    chart.draw_series(p.starts.iter().map(|s| {
        let c = if s.converged { good } else { bad };
        Circle::new((s.a, s.b), 2, c.filled())
    }))?;
    let boundary = ellipse(set, p.slice, 720);
    chart.draw_series(LineSeries::new(boundary, BLACK.stroke_width(2)))?;
    if !p.zoomed {
        // At this scale the set is below a pixel: mark where it is.
        chart.draw_series(std::iter::once(Circle::new(
            (0.0, 0.0),
            4,
            BLACK.stroke_width(1),
        )))?;
    }
    Ok(())
}
