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

/// Writes every figure of `sim` into `dir`; returns the files written. `variant` (e.g. "lee law,
/// noise") is appended to the titles when the run differs from the thesis set-up. `thesis` says the
/// run is a thesis manoeuvre on the thesis platform (`simulate::is_thesis_run`): only then do files
/// and titles carry the thesis's figure numbers.
pub fn write_figures(
    sim: &Simulation,
    dir: &Path,
    variant: &str,
    thesis: bool,
) -> Result<Vec<PathBuf>, CliError> {
    let mut written = Vec::new();
    let name = crate::cmd::output::escape_controls(&sim.scenario.name);
    for kind in FigureKind::ALL {
        let number = if thesis {
            thesis_number(&sim.scenario.name, kind)
        } else {
            None
        };
        // For the thesis manoeuvres draw the thesis figures only (7.16 exists for 7.3.2 alone).
        if thesis && number.is_none() {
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
        let title = if variant.is_empty() {
            title
        } else {
            format!("{title} [{variant}]")
        };
        let path = dir.join(file);
        draw(sim, kind, &title, &path).map_err(|e| CliError::Io {
            path: path.display().to_string(),
            message: format!("drawing failed: {e}"),
        })?;
        written.push(path);
    }
    Ok(written)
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

/// A named curve.
struct Curve {
    name: String,
    values: Vec<f64>,
    dashed: bool,
}

fn curves3(log: &[LogRow], prefix: &str, f: impl Fn(&LogRow) -> [f64; 3]) -> Vec<Curve> {
    ["x", "y", "z"]
        .iter()
        .enumerate()
        .map(|(i, c)| Curve {
            name: format!("{prefix}_{c}"),
            values: log.iter().map(|r| f(r)[i]).collect(),
            dashed: false,
        })
        .collect()
}

fn constant(name: &str, value: f64, len: usize) -> Curve {
    Curve {
        name: name.into(),
        values: vec![value; len],
        dashed: true,
    }
}

fn draw(sim: &Simulation, kind: FigureKind, title: &str, path: &Path) -> DrawResult {
    let log = &sim.log;
    let t: Vec<f64> = log.iter().map(|r| r.t).collect();
    let len = log.len();
    let n = sim.n;
    let rotors = |name: &str, f: &dyn Fn(&LogRow) -> &[f64]| -> Vec<Curve> {
        (0..n)
            .map(|i| Curve {
                name: format!("{name}{}", i + 1),
                values: log.iter().map(|r| f(r)[i]).collect(),
                dashed: false,
            })
            .collect()
    };
    let panels: Vec<(&str, &str, Vec<Curve>)> = match kind {
        FigureKind::Position => {
            let mut c = curves3(log, "p", |r| r.p);
            for (i, axis) in ["x", "y", "z"].iter().enumerate() {
                c.push(constant(
                    &format!("p_r,{axis}"),
                    sim.scenario.reference.position[i],
                    len,
                ));
            }
            vec![("", "position [m]", c)]
        }
        FigureKind::Velocities => vec![
            ("(a) velocity v", "v [m/s]", curves3(log, "v", |r| r.v)),
            (
                "(b) angular velocity ω",
                "ω [rad/s]",
                curves3(log, "ω", |r| r.omega),
            ),
        ],
        FigureKind::Attitude => vec![
            (
                "(a) attitude error e_R",
                "e_R [-]",
                curves3(log, "e_R", |r| r.e_r),
            ),
            (
                "(b) attitude error function Ψ(R, R_d)",
                "Ψ [-]",
                vec![
                    Curve {
                        name: "Ψ".into(),
                        values: log.iter().map(|r| r.psi).collect(),
                        dashed: false,
                    },
                    constant("Ψ = 1 (6.7)", 1.0, len),
                ],
            ),
        ],
        FigureKind::Inputs => {
            let mut thrust = rotors("T", &|r| &r.thrust[..]);
            let limits = sim_limits(sim);
            thrust.push(constant("limits", limits[0], len));
            thrust.push(constant("", limits[1], len));
            vec![
                (
                    "(a) spinning rates u (applied)",
                    "u [(rad/s)²]",
                    rotors("u", &|r| &r.u[..]),
                ),
                ("(b) rotor thrusts T_i = c_f u_i", "T [N]", thrust),
            ]
        }
        FigureKind::HeadingProjection => vec![(
            "",
            "f̂_r · R_r e1 [-]",
            vec![Curve {
                name: "f̂_r · R_r e1".into(),
                values: log.iter().map(|r| r.heading_projection).collect(),
                dashed: false,
            }],
        )],
        FigureKind::SpuriousForce => vec![
            (
                "(a) spurious force P*⊥ R F1 F2† τ_r (5.21)",
                "f_s [N]",
                curves3(log, "f_s", |r| r.spurious_force),
            ),
            (
                "(b) desired angular velocity ω_d (D.6)",
                "ω_d [rad/s]",
                curves3(log, "ω_d", |r| r.omega_d),
            ),
        ],
    };

    let height = 420 * panels.len() as u32 + 60;
    let root = SVGBackend::new(path, (1000, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 22))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, (sub, y_label, curves)) in areas.iter().zip(&panels) {
        panel(area, sub, y_label, &t, curves)?;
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

fn panel(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    sub: &str,
    y_label: &str,
    t: &[f64],
    curves: &[Curve],
) -> DrawResult {
    let finite = curves
        .iter()
        .flat_map(|c| c.values.iter().copied())
        .filter(|v| v.is_finite());
    let (mut lo, mut hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 1.0);
    }
    // The same panel as a failure figure's, with no instants marked.
    panel_with_markers(area, sub, y_label, t, curves, &[], (lo, hi))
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
    let series = |name: &str, f: &dyn Fn(&LogRow) -> f64| Curve {
        name: name.into(),
        values: log.iter().map(f).collect(),
        dashed: false,
    };
    let n = sim.n;
    let mut thrust: Vec<Curve> = (0..n)
        .map(|i| series(&format!("T{}", i + 1), &|r| r.thrust[i]))
        .collect();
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
    let figures: Vec<(&str, &str, Vec<(&str, &str, Vec<Curve>)>)> = vec![
        (
            "failure_position",
            "position error",
            vec![("e_p = p − p_r", "e_p [m]", position)],
        ),
        (
            "failure_attitude",
            "attitude error",
            vec![
                ("(a) e_R (5.9)", "e_R [-]", curves3(log, "e_R", |r| r.e_r)),
                (
                    "(b) Ψ(R, R_d) (5.8)",
                    "Ψ [-]",
                    vec![series("Ψ", &|r| r.psi)],
                ),
            ],
        ),
        (
            "failure_inputs",
            "rotor thrusts",
            vec![("rotor thrusts T_i = c_f u_i (applied)", "T [N]", thrust)],
        ),
    ];
    let t: Vec<f64> = log.iter().map(|r| r.t).collect();
    let mut written = Vec::new();
    for (file, what, panels) in figures {
        let title = format!(
            "{platform}, {}: {what} — {event} (not a thesis figure)",
            sim.scenario.name
        );
        let path = dir.join(format!("{file}.svg"));
        draw_marked(&path, &title, &t, &panels, &markers).map_err(|e| CliError::Io {
            path: path.display().to_string(),
            message: format!("drawing failed: {e}"),
        })?;
        written.push(path);
    }
    Ok(written)
}

fn draw_marked(
    path: &Path,
    title: &str,
    t: &[f64],
    panels: &[(&str, &str, Vec<Curve>)],
    markers: &[(f64, String)],
) -> DrawResult {
    let height = 420 * panels.len() as u32 + 60;
    let root = SVGBackend::new(path, (1000, height)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 18))?;
    let areas = root.split_evenly((panels.len(), 1));
    for (area, (sub, y_label, curves)) in areas.iter().zip(panels) {
        // The markers are drawn as two-point dashed curves spanning the panel's value range.
        let (lo, hi) = curves
            .iter()
            .flat_map(|c| c.values.iter().copied())
            .filter(|v| v.is_finite())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let (lo, hi) = if lo.is_finite() {
            (lo, hi)
        } else {
            (-1.0, 1.0)
        };
        panel_with_markers(area, sub, y_label, t, curves, markers, (lo, hi))?;
    }
    root.present()?;
    Ok(())
}

fn panel_with_markers(
    area: &DrawingArea<SVGBackend<'_>, Shift>,
    sub: &str,
    y_label: &str,
    t: &[f64],
    curves: &[Curve],
    markers: &[(f64, String)],
    (lo, hi): (f64, f64),
) -> DrawResult {
    let (t0, t1) = (
        t.first().copied().unwrap_or(0.0),
        t.last().copied().unwrap_or(1.0).max(1e-9),
    );
    let pad = ((hi - lo) * 0.06).max(1e-6 * (1.0 + hi.abs()));
    let (y0, y1) = (lo - pad, hi + pad);
    let mut chart = ChartBuilder::on(area)
        .caption(sub, ("sans-serif", 17))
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
    for c in curves {
        let pts = decimate(t, &c.values);
        if c.dashed {
            let style = BLACK.mix(0.55).stroke_width(1);
            let s = chart.draw_series(DashedLineSeries::new(pts, 6, 4, style))?;
            if !c.name.is_empty() {
                s.label(c.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
        } else {
            let color = COLORS[solid % COLORS.len()];
            solid += 1;
            chart
                .draw_series(LineSeries::new(pts, color.stroke_width(2)))?
                .label(c.name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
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
