//! The figures of Sec. 7.3 as SVG (plotters' SVG backend writes `<text>` elements, so no font is
//! needed at build time; the viewer renders them).
//!
//! One figure per thesis figure: 7.6–7.10 (7.3.1), 7.12–7.17 (7.3.2), 7.19–7.23 (7.3.3); other
//! scenarios get the same six kinds without a thesis number.

use std::path::{Path, PathBuf};

use model::simulation::{LogRow, Simulation};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::cmd::CliError;

/// What a figure shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FigureKind {
    Position,
    Velocities,
    Attitude,
    Inputs,
    HeadingProjection,
    SpuriousForce,
}

impl FigureKind {
    const ALL: [FigureKind; 6] = [
        FigureKind::Position,
        FigureKind::Velocities,
        FigureKind::Attitude,
        FigureKind::Inputs,
        FigureKind::HeadingProjection,
        FigureKind::SpuriousForce,
    ];

    fn slug(self) -> &'static str {
        match self {
            FigureKind::Position => "position",
            FigureKind::Velocities => "velocities",
            FigureKind::Attitude => "attitude",
            FigureKind::Inputs => "inputs",
            FigureKind::HeadingProjection => "heading_projection",
            FigureKind::SpuriousForce => "spurious_force",
        }
    }

    fn caption(self) -> &'static str {
        match self {
            FigureKind::Position => "Position p of the quadrotor and the reference p_r",
            FigureKind::Velocities => "Linear and angular velocity",
            FigureKind::Attitude => "Attitude tracking error e_R and error function Ψ(R, R_d)",
            FigureKind::Inputs => "Control inputs: spinning rates u and rotor thrusts T_i",
            FigureKind::HeadingProjection => "Projection of f̂_r onto the heading R_r e1",
            FigureKind::SpuriousForce => "Spurious force and desired angular velocity ω_d",
        }
    }
}

/// The thesis figure number of `kind` for a built-in scenario, if the thesis has that figure.
pub fn thesis_number(scenario: &str, kind: FigureKind) -> Option<&'static str> {
    use FigureKind::*;
    Some(match (scenario, kind) {
        ("7.3.1", Position) => "7.6",
        ("7.3.1", Velocities) => "7.7",
        ("7.3.1", Attitude) => "7.8",
        ("7.3.1", Inputs) => "7.9",
        ("7.3.1", SpuriousForce) => "7.10",
        ("7.3.2", Position) => "7.12",
        ("7.3.2", Velocities) => "7.13",
        ("7.3.2", Attitude) => "7.14",
        ("7.3.2", Inputs) => "7.15",
        ("7.3.2", HeadingProjection) => "7.16",
        ("7.3.2", SpuriousForce) => "7.17",
        ("7.3.3", Position) => "7.19",
        ("7.3.3", Velocities) => "7.20",
        ("7.3.3", Attitude) => "7.21",
        ("7.3.3", Inputs) => "7.22",
        ("7.3.3", SpuriousForce) => "7.23",
        _ => return None,
    })
}

/// Whether to draw the figures (`--no-figures` skips them).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Figures {
    Draw,
    Skip,
}

/// Whether files and titles carry the thesis's figure numbers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Numbering {
    /// The run is a thesis manoeuvre on the thesis platform (`simulate::is_thesis_run`).
    Thesis,
    /// Any other run: files named by what they show.
    Own,
}

/// The figures of a run of `scenario`: (kind, file name, title without the variant).
fn figure_list(scenario: &str, numbering: Numbering) -> Vec<(FigureKind, String, String)> {
    let name = crate::cmd::output::escape_controls(scenario);
    let mut list = Vec::new();
    for kind in FigureKind::ALL {
        let number = match numbering {
            Numbering::Thesis => thesis_number(scenario, kind),
            Numbering::Own => None,
        };
        // For the thesis manoeuvres draw the thesis figures only (7.16 exists for 7.3.2 alone).
        if numbering == Numbering::Thesis && number.is_none() {
            continue;
        }
        let (file, title) = match number {
            Some(n) => (
                format!("fig_{}_{}.svg", n.replace('.', "_"), kind.slug()),
                format!("Fig. {n} — {} ({name})", kind.caption()),
            ),
            None => (
                format!("{}.svg", kind.slug()),
                format!(
                    "{name} — {}",
                    kind.caption()
                        .replace("of the quadrotor", "of the platform")
                ),
            ),
        };
        list.push((kind, file, title));
    }
    list
}

/// The failure figures' file names (`simulate --fail`).
const FAILURE_FIGURES: [&str; 3] = ["failure_position", "failure_attitude", "failure_inputs"];

/// Every figure file a run of `scenario` writes into `dir` (planned before the run, so `--json`
/// naming one of them is refused: cmd::output).
pub fn planned_files(
    scenario: &str,
    numbering: Numbering,
    failure: bool,
    dir: &Path,
) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = figure_list(scenario, numbering)
        .into_iter()
        .map(|(_, f, _)| dir.join(f))
        .collect();
    if failure {
        files.extend(FAILURE_FIGURES.iter().map(|f| dir.join(format!("{f}.svg"))));
    }
    files
}

/// Draws an SVG into memory with `draw`, then writes it atomically (cmd::output): a failed draw
/// or write leaves no half-written figure.
fn write_svg(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<SVGBackend<'_>, Shift>) -> DrawResult,
) -> Result<(), CliError> {
    let mut svg = String::new();
    draw(SVGBackend::with_string(&mut svg, size).into_drawing_area()).map_err(|e| {
        CliError::Io {
            path: path.display().to_string(),
            message: format!("drawing failed: {e}"),
        }
    })?;
    crate::cmd::output::write_atomic(path, svg.as_bytes())
}

/// Writes every figure of `sim` into `dir`; returns the files written. `variant` (e.g. "lee law,
/// noise") is appended to the titles when the run differs from the thesis set-up. Only with
/// [`Numbering::Thesis`] do files and titles carry the thesis's figure numbers.
pub fn write_figures(
    sim: &Simulation,
    dir: &Path,
    variant: &str,
    numbering: Numbering,
) -> Result<Vec<PathBuf>, CliError> {
    let mut written = Vec::new();
    for (kind, file, title) in figure_list(&sim.scenario.name, numbering) {
        let title = if variant.is_empty() {
            title
        } else {
            format!("{title} [{variant}]")
        };
        let path = dir.join(file);
        let panels = panels(sim, kind);
        let height = 420 * panels.len() as u32 + 60;
        write_svg(&path, (1000, height), |root| {
            draw(root, &title, &sim_times(sim), &panels, &[])
        })?;
        written.push(path);
    }
    Ok(written)
}

fn sim_times(sim: &Simulation) -> Vec<f64> {
    sim.log.iter().map(|r| r.t).collect()
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
];

/// How a curve is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Line {
    /// Solid, the next colour of the palette.
    Auto,
    /// A grey dashed constant (limits, thresholds).
    Dashed,
    /// The reference of component k: dashed in the colour of the k-th solid curve (Fig. 7.6's
    /// p_r,x, p_r,y, p_r,z each beside its p component, not three greys).
    Reference(usize),
    /// Rotor i: its own colour and its own dash pattern, so equal values (hover) still show every
    /// rotor (Fig. 7.9: four u curves on top of each other).
    Rotor(usize),
}

/// Whether a curve sets the y range of its panel.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scale {
    /// The axis is scaled to include it.
    Data,
    /// A bound drawn only if it falls within the data's range (Ψ = 1 must not flatten a 0.03 peak);
    /// the caption says when it is off the scale.
    BoundOnly,
}

/// A named curve.
struct Curve {
    name: String,
    values: Vec<f64>,
    line: Line,
    scale: Scale,
}

impl Curve {
    fn new(name: impl Into<String>, values: Vec<f64>, line: Line) -> Self {
        Curve {
            name: name.into(),
            values,
            line,
            scale: Scale::Data,
        }
    }
}

/// A panel: caption, y label, curves.
type Panel = (String, String, Vec<Curve>);

fn curves3(log: &[LogRow], prefix: &str, f: impl Fn(&LogRow) -> [f64; 3]) -> Vec<Curve> {
    ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(i, c)| {
            Curve::new(
                format!("{prefix}_{c}"),
                log.iter().map(|r| f(r)[i]).collect(),
                Line::Auto,
            )
        })
        .collect()
}

fn constant(name: &str, value: f64, len: usize) -> Curve {
    Curve::new(name, vec![value; len], Line::Dashed)
}

fn rotors(sim: &Simulation, name: &str, f: &dyn Fn(&LogRow) -> &[f64]) -> Vec<Curve> {
    (0..sim.n)
        .map(|i| {
            Curve::new(
                format!("{name}{}", i + 1),
                sim.log.iter().map(|r| f(r)[i]).collect(),
                Line::Rotor(i),
            )
        })
        .collect()
}

fn panels(sim: &Simulation, kind: FigureKind) -> Vec<Panel> {
    let log = &sim.log;
    let len = log.len();
    let p = |a: &str, b: &str, c: Vec<Curve>| (a.to_string(), b.to_string(), c);
    match kind {
        FigureKind::Position => {
            let mut c = curves3(log, "p", |r| r.p);
            for (i, axis) in ["x", "y", "z"].iter().enumerate() {
                c.push(Curve::new(
                    format!("p_r,{axis} (reference)"),
                    vec![sim.scenario.reference.position[i]; len],
                    Line::Reference(i),
                ));
            }
            vec![p("", "position [m]", c)]
        }
        FigureKind::Velocities => vec![
            p("(a) velocity v", "v [m/s]", curves3(log, "v", |r| r.v)),
            p(
                "(b) angular velocity ω",
                "ω [rad/s]",
                curves3(log, "ω", |r| r.omega),
            ),
        ],
        FigureKind::Attitude => {
            let mut bound = constant("Ψ = 1, the bound of (6.7)", 1.0, len);
            bound.scale = Scale::BoundOnly;
            vec![
                p(
                    "(a) attitude error e_R",
                    "e_R [-]",
                    curves3(log, "e_R", |r| r.e_r),
                ),
                p(
                    "(b) attitude error function Ψ(R, R_d)",
                    "Ψ [-]",
                    vec![
                        Curve::new("Ψ", log.iter().map(|r| r.psi).collect(), Line::Auto),
                        bound,
                    ],
                ),
            ]
        }
        FigureKind::Inputs => {
            let mut thrust = rotors(sim, "T", &|r| &r.thrust[..]);
            let limits = sim_limits(sim);
            thrust.push(constant("limits", limits[0], len));
            thrust.push(constant("", limits[1], len));
            // Where the rotors' curves coincide (hover) they hide each other in (a): (c) shows
            // each rotor's difference from the mean on its own scale.
            let n = sim.n.max(1);
            let mean = |r: &LogRow| r.u[..n].iter().sum::<f64>() / n as f64;
            let deviation = (0..sim.n)
                .map(|i| {
                    Curve::new(
                        format!("u{} − ū", i + 1),
                        log.iter().map(|r| r.u[i] - mean(r)).collect(),
                        Line::Rotor(i),
                    )
                })
                .collect();
            vec![
                p(
                    "(a) spinning rates u (applied)",
                    "u [(rad/s)²]",
                    rotors(sim, "u", &|r| &r.u[..]),
                ),
                p("(b) rotor thrusts T_i = c_f u_i", "T [N]", thrust),
                p(
                    "(c) each rotor's difference from the mean ū over the rotors (where (a) overlaps)",
                    "u_i − ū [(rad/s)²]",
                    deviation,
                ),
            ]
        }
        FigureKind::HeadingProjection => vec![p(
            "",
            "f̂_r · R_r e1 [-]",
            vec![Curve::new(
                "f̂_r · R_r e1",
                log.iter().map(|r| r.heading_projection).collect(),
                Line::Auto,
            )],
        )],
        FigureKind::SpuriousForce => vec![
            p(
                "(a) spurious force P*⊥ R F1 F2† τ_r (5.21)",
                "f_s [N]",
                curves3(log, "f_s", |r| r.spurious_force),
            ),
            p(
                "(b) desired angular velocity ω_d (D.6)",
                "ω_d [rad/s]",
                curves3(log, "ω_d", |r| r.omega_d),
            ),
        ],
    }
}

/// Draws a titled stack of panels, with vertical markers at given instants (failure runs).
fn draw(
    root: DrawingArea<SVGBackend<'_>, Shift>,
    title: &str,
    t: &[f64],
    panels: &[Panel],
    markers: &[(f64, String)],
) -> DrawResult {
    root.fill(&WHITE)?;
    let size = if markers.is_empty() { 22 } else { 18 };
    let root = root.titled(title, ("sans-serif", size))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, (sub, y_label, curves)) in areas.iter().zip(panels) {
        panel(area, sub, y_label, t, curves, markers)?;
    }
    root.present()?;
    Ok(())
}

fn sim_limits(sim: &Simulation) -> [f64; 2] {
    sim.summary
        .rotors
        .first()
        .map_or([0.0, f64::INFINITY], |r| r.thrust_limits)
}

/// At most this many points per curve: longer curves keep each bucket's min and max (the envelope
/// survives, so saturation chatter stays visible).
const MAX_POINTS: usize = 2500;

fn decimate(t: &[f64], y: &[f64]) -> Vec<(f64, f64)> {
    if t.len() <= MAX_POINTS {
        return t
            .iter()
            .copied()
            .zip(y.iter().copied())
            .filter(|p| p.1.is_finite())
            .collect();
    }
    let bucket = t.len().div_ceil(MAX_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_POINTS + 2);
    for start in (0..t.len()).step_by(bucket) {
        let end = (start + bucket).min(t.len());
        let (mut lo, mut hi) = (start, start);
        for k in start..end {
            if y[k] < y[lo] {
                lo = k;
            }
            if y[k] > y[hi] {
                hi = k;
            }
        }
        for k in if lo <= hi { [lo, hi] } else { [hi, lo] } {
            if y[k].is_finite() {
                out.push((t[k], y[k]));
            }
        }
    }
    out
}

/// The y range of a panel: the finite values of the curves that scale the axis.
fn data_range(curves: &[Curve]) -> (f64, f64) {
    let (lo, hi) = curves
        .iter()
        .filter(|c| c.scale == Scale::Data)
        .flat_map(|c| c.values.iter().copied())
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if lo.is_finite() {
        (lo, hi)
    } else {
        (-1.0, 1.0)
    }
}

/// The dash pattern (dash, gap) [px] and stroke width of rotor i.
fn rotor_pattern(i: usize) -> Option<(u32, u32, u32)> {
    match i % 4 {
        0 => None,
        1 => Some((12, 6, 2)),
        2 => Some((5, 4, 2)),
        _ => Some((2, 4, 3)),
    }
}

fn panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    sub: &str,
    y_label: &str,
    t: &[f64],
    curves: &[Curve],
    markers: &[(f64, String)],
) -> DrawResult {
    let (lo, hi) = data_range(curves);
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0).max(1e-9),
    );
    let pad = ((hi - lo) * 0.06).max(1e-6 * (1.0 + hi.abs()));
    let (y0, y1) = (lo - pad, hi + pad);
    let in_range = |c: &Curve| {
        c.scale == Scale::Data
            || c.values
                .iter()
                .filter(|v| v.is_finite())
                .all(|v| (y0..=y1).contains(v))
    };
    // A bound off the scale is named in the caption rather than drawn (it would squash the data).
    let off: Vec<&str> = curves
        .iter()
        .filter(|c| !in_range(c))
        .map(|c| c.name.as_str())
        .collect();
    let caption = if off.is_empty() {
        sub.to_string()
    } else {
        format!(
            "{sub} — axis scaled to the data (peak {}); off the scale: {}",
            bounds::report::text::sig(hi, 3),
            off.join(", ")
        )
    };
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(72)
        .build_cartesian_2d(t0..t1, y0..y1)?;
    chart
        .configure_mesh()
        .x_desc("t [s]")
        .y_desc(y_label)
        .label_style(("sans-serif", 14))
        .draw()?;
    let mut solid = 0;
    for c in curves.iter().filter(|c| in_range(c)) {
        let pts = decimate(t, &c.values);
        let (color, pattern) = match c.line {
            Line::Auto => {
                solid += 1;
                (COLORS[(solid - 1) % COLORS.len()], None)
            }
            Line::Dashed => (RGBColor(110, 110, 110), Some((6, 4, 1))),
            Line::Reference(k) => (COLORS[k % COLORS.len()], Some((9, 5, 2))),
            Line::Rotor(i) => (COLORS[i % COLORS.len()], rotor_pattern(i)),
        };
        let style = match (c.line, pattern) {
            (Line::Rotor(0), None) => color.stroke_width(3),
            (_, None) => color.stroke_width(2),
            (_, Some((_, _, w))) => color.stroke_width(w),
        };
        let series = match pattern {
            None => chart.draw_series(LineSeries::new(pts, style))?,
            Some((dash, gap, _)) => {
                chart.draw_series(DashedLineSeries::new(pts, dash, gap, style))?
            }
        };
        if !c.name.is_empty() {
            series
                .label(c.name.as_str())
                .legend(move |(x, y)| match pattern {
                    None => PathElement::new(vec![(x, y), (x + 24, y)], style),
                    // A short dash in the legend: two segments of the pattern.
                    Some((dash, _, _)) => {
                        let d = (dash as i32).min(10);
                        PathElement::new(vec![(x, y), (x + d, y)], style)
                    }
                });
        }
    }
    for (k, (tm, label)) in markers.iter().enumerate() {
        let color = if k == 0 { RED } else { RGBColor(0, 128, 0) };
        let style = color.stroke_width(2);
        chart
            .draw_series(DashedLineSeries::new(
                vec![(*tm, y0), (*tm, y1)],
                8,
                5,
                style,
            ))?
            .label(format!("{label} (t = {tm:.3} s)"))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font(("sans-serif", 14))
        .draw()?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Failure runs (`simulate --fail`): not thesis figures
// ---------------------------------------------------------------------------------------------

/// The three figures of a run with a rotor failure — position error, attitude error, rotor thrusts —
/// with the failure instant and (if applied) the reconfiguration instant marked by vertical lines.
/// Nothing for a run without a failure. Titles say "not a thesis figure".
pub fn write_failure_figures(sim: &Simulation, dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    let Some(f) = &sim.summary.failure else {
        return Ok(Vec::new());
    };
    let mut markers = vec![(f.time, format!("rotor {} fails", f.rotor))];
    let mut event = format!("rotor {} fails at {:.3} s", f.rotor, f.time);
    if let Some(t) = f.reconfiguration.time {
        markers.push((t, "reconfigured".to_string()));
        event += &format!(", controller reconfigured at {t:.3} s");
    } else {
        event += ", no reconfiguration";
    }
    let platform = Path::new(&sim.scenario.platform)
        .file_stem()
        .map_or(sim.scenario.platform.clone(), |s| {
            s.to_string_lossy().into_owned()
        });
    let log = &sim.log;
    let len = log.len();
    let norm = |v: [f64; 3]| (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    let series = |name: &str, f: &dyn Fn(&LogRow) -> f64| {
        Curve::new(name, log.iter().map(f).collect(), Line::Auto)
    };
    let mut thrust = rotors(sim, "T", &|r| &r.thrust[..]);
    let limits = sim_limits(sim);
    thrust.push(constant("limits", limits[0], len));
    if limits[1].is_finite() {
        thrust.push(constant("", limits[1], len));
    }
    let mut position = curves3(log, "e_p", |r| r.e_p);
    position.push(series("‖e_p‖", &|r| norm(r.e_p)));
    position.push(constant(
        "5 cm (recovery)",
        f.recovery.position_tolerance,
        len,
    ));
    let p = |a: &str, b: &str, c: Vec<Curve>| (a.to_string(), b.to_string(), c);
    let figures: Vec<(&str, &str, Vec<Panel>)> = vec![
        (
            FAILURE_FIGURES[0],
            "position error",
            vec![p("e_p = p − p_r", "e_p [m]", position)],
        ),
        (
            FAILURE_FIGURES[1],
            "attitude error",
            vec![
                p("(a) e_R (5.9)", "e_R [-]", curves3(log, "e_R", |r| r.e_r)),
                p(
                    "(b) Ψ(R, R_d) (5.8)",
                    "Ψ [-]",
                    vec![series("Ψ", &|r| r.psi)],
                ),
            ],
        ),
        (
            FAILURE_FIGURES[2],
            "rotor thrusts",
            vec![p("rotor thrusts T_i = c_f u_i (applied)", "T [N]", thrust)],
        ),
    ];
    let t = sim_times(sim);
    let mut written = Vec::new();
    for (file, what, panels) in figures {
        let title = format!(
            "{platform}, {}: {what} — {event} (not a thesis figure)",
            sim.scenario.name
        );
        let path = dir.join(format!("{file}.svg"));
        let height = 420 * panels.len() as u32 + 60;
        write_svg(&path, (1000, height), |root| {
            draw(root, &title, &t, &panels, &markers)
        })?;
        written.push(path);
    }
    Ok(written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_thesis_figure_has_a_number_and_only_those() {
        let numbers: Vec<&str> = ["7.3.1", "7.3.2", "7.3.3"]
            .iter()
            .flat_map(|s| {
                FigureKind::ALL
                    .iter()
                    .filter_map(move |k| thesis_number(s, *k))
            })
            .collect();
        assert_eq!(
            numbers,
            [
                "7.6", "7.7", "7.8", "7.9", "7.10", "7.12", "7.13", "7.14", "7.15", "7.16", "7.17",
                "7.19", "7.20", "7.21", "7.22", "7.23"
            ]
        );
        assert_eq!(thesis_number("mine", FigureKind::Position), None);
    }

    #[test]
    fn decimation_keeps_the_envelope() {
        let t: Vec<f64> = (0..100_000).map(|k| k as f64).collect();
        let y: Vec<f64> = (0..100_000)
            .map(|k| if k == 54_321 { 9.0 } else { (k % 2) as f64 })
            .collect();
        let d = decimate(&t, &y);
        assert!(d.len() <= MAX_POINTS + 2);
        assert!(d.iter().any(|p| p.1 == 9.0) && d.iter().any(|p| p.1 == 0.0));
        assert!(d.windows(2).all(|w| w[0].0 <= w[1].0), "time order");
    }
}
