//! `gains --map c1|c2 --out DIR`: heat maps like Fig. 7.3 (the width of the c1 interval (6.8) over
//! (k_p, k_v)) and Fig. 7.4 (the width of the c2 interval (6.9)–(6.10) over (k_p, k_v), one map per
//! k_R slice). The numbers are `bounds::maps`; the drawing is here: axes with ticks and units, a
//! colour bar that says what the colour means and its scale, grey for an empty interval. Each map
//! is written as CSV and SVG, atomically (cmd::output), drawn to a string so the bytes are the same
//! on every run.

use std::path::{Path, PathBuf};

use bounds::maps::{Map, c1_map, c2_maps};
use bounds::{Analysis, W2Variant};
use plotters::prelude::*;

use super::CliError;
use super::output::write_atomic;

/// Which Fig. 7.3/7.4-like map to draw.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MapKind {
    C1,
    C2,
}

/// The k_R slices of the c2 map [N·m/rad] (8.16 is (7.6)).
pub const KR_SLICES: [f64; 4] = [2.0, 4.0, 8.16, 16.0];
/// The (k_p, k_v) box of every map and its resolution.
const KP_RANGE: (f64, f64) = (0.05, 5.0);
const KV_RANGE: (f64, f64) = (0.05, 5.0);
const CELLS: usize = 80;

fn stem(kind: MapKind) -> &'static str {
    match kind {
        MapKind::C1 => "c1",
        MapKind::C2 => "c2",
    }
}

fn count(kind: MapKind) -> usize {
    match kind {
        MapKind::C1 => 1,
        MapKind::C2 => KR_SLICES.len(),
    }
}

/// Every file `--map kind` writes into `dir` (planned before the work).
pub fn files(kind: MapKind, dir: &Path) -> Vec<PathBuf> {
    (0..count(kind))
        .flat_map(|i| ["csv", "svg"].map(|ext| dir.join(format!("{}_{i}.{ext}", stem(kind)))))
        .collect()
}

/// What a map shows: title, colour-bar label.
fn describe(kind: MapKind, an: &Analysis, variant: W2Variant, slice: usize) -> (String, String) {
    let statement = bounds::report::text::statement_words(variant);
    match kind {
        MapKind::C1 => (
            format!(
                "width of the c1 interval (6.8), ψ = {} (like Fig. 7.3)",
                bounds::report::text::sig(an.params.psi, 6)
            ),
            "c1^max [kg/s]".into(),
        ),
        MapKind::C2 => (
            format!(
                "width of the c2 interval (6.9)–(6.10), k_R = {} N·m/rad, {statement} (like Fig. 7.4)",
                KR_SLICES[slice]
            ),
            "c2^max − c2^min [kg·m²/s]".into(),
        ),
    }
}

/// Computes the maps, writes `<c1|c2>_<i>.csv` and `.svg` into `dir`; returns the files written.
pub fn write_maps(
    an: &Analysis,
    kind: MapKind,
    variant: W2Variant,
    dir: &Path,
) -> Result<Vec<PathBuf>, CliError> {
    let maps = match kind {
        MapKind::C1 => vec![c1_map(an, KP_RANGE, KV_RANGE, CELLS)],
        MapKind::C2 => c2_maps(an, variant, KP_RANGE, KV_RANGE, &KR_SLICES, CELLS),
    };
    let mut written = Vec::new();
    for (i, m) in maps.iter().enumerate() {
        let (title, value_label) = describe(kind, an, variant, i);
        let base = dir.join(format!("{}_{i}", stem(kind)));
        let svg = heat_map_svg(m, &title, &value_label).map_err(|e| CliError::Io {
            path: base.with_extension("svg").display().to_string(),
            message: format!("drawing failed: {e}"),
        })?;
        for (ext, text) in [("csv", m.to_csv()), ("svg", svg)] {
            let path = base.with_extension(ext);
            write_atomic(&path, text.as_bytes())?;
            written.push(path);
        }
    }
    Ok(written)
}

/// A perceptually ordered colour scale (viridis, 9 anchors, linear in between): dark blue for
/// small, yellow for large — readable in grey scale too.
pub fn viridis(t: f64) -> RGBColor {
    const ANCHORS: [(u8, u8, u8); 9] = [
        (68, 1, 84),
        (71, 44, 122),
        (59, 81, 139),
        (44, 113, 142),
        (33, 144, 141),
        (39, 173, 129),
        (92, 200, 99),
        (170, 220, 50),
        (253, 231, 37),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * (ANCHORS.len() - 1) as f64;
    let k = (x.floor() as usize).min(ANCHORS.len() - 2);
    let f = x - k as f64;
    let mix = |a: u8, b: u8| (a as f64 + (b as f64 - a as f64) * f).round() as u8;
    let (a, b) = (ANCHORS[k], ANCHORS[k + 1]);
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

type DrawResult = Result<(), Box<dyn std::error::Error>>;

/// The heat map of `m` with axes, ticks, units and a colour bar, as SVG text.
pub fn heat_map_svg(m: &Map, title: &str, value_label: &str) -> Result<String, String> {
    let mut buf = String::new();
    draw(&mut buf, m, title, value_label).map_err(|e| e.to_string())?;
    Ok(buf)
}

fn cell_edges(c: &[f64]) -> (f64, f64, f64) {
    let step = if c.len() > 1 {
        (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64
    } else {
        1.0
    };
    (c[0] - step / 2.0, c[c.len() - 1] + step / 2.0, step)
}

fn draw(buf: &mut String, m: &Map, title: &str, value_label: &str) -> DrawResult {
    let finite = m.values.iter().flatten().copied().filter(|v| v.is_finite());
    let (lo, hi) = finite.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let empty_everywhere = !lo.is_finite();
    let (lo, hi) = if empty_everywhere {
        (0.0, 1.0)
    } else if hi > lo {
        (lo, hi)
    } else {
        (lo, lo + 1e-12_f64.max(lo.abs() * 1e-9))
    };
    let root = SVGBackend::with_string(buf, (820, 640)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled(title, ("sans-serif", 17))?;
    let (plot, bar) = root.split_horizontally(680);
    if m.x.is_empty() || m.y.is_empty() {
        root.present()?;
        return Ok(());
    }
    let (x0, x1, dx) = cell_edges(&m.x);
    let (y0, y1, dy) = cell_edges(&m.y);
    let mut chart = ChartBuilder::on(&plot)
        .margin(14)
        .x_label_area_size(46)
        .y_label_area_size(64)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc("position gain k_p [N/m]")
        .y_desc("velocity gain k_v [N·s/m]")
        .x_labels(11)
        .y_labels(11)
        .label_style(("sans-serif", 13))
        .draw()?;
    let grey = RGBColor(200, 200, 200);
    chart.draw_series(m.y.iter().enumerate().flat_map(|(j, &y)| {
        m.x.iter().enumerate().map(move |(i, &x)| {
            let v = m.values[j][i];
            let color = if v.is_finite() {
                viridis((v - lo) / (hi - lo))
            } else {
                grey
            };
            // Each cell overlaps its neighbours by 2 % so renderers leave no hairline seams.
            let (hx, hy) = (0.51 * dx, 0.51 * dy);
            Rectangle::new([(x - hx, y - hy), (x + hx, y + hy)], color.filled())
        })
    }))?;
    colour_bar(&bar, lo, hi, value_label, empty_everywhere)?;
    root.present()?;
    Ok(())
}

fn colour_bar(
    area: &DrawingArea<SVGBackend<'_>, plotters::coord::Shift>,
    lo: f64,
    hi: f64,
    value_label: &str,
    empty_everywhere: bool,
) -> DrawResult {
    let mut chart = ChartBuilder::on(area)
        .margin_top(14)
        .margin_bottom(60)
        .margin_right(8)
        .y_label_area_size(78)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    chart
        .configure_mesh()
        .disable_mesh()
        .disable_x_axis()
        .y_desc(value_label)
        .y_labels(8)
        .label_style(("sans-serif", 12))
        .draw()?;
    let steps = 100;
    if !empty_everywhere {
        chart.draw_series((0..steps).map(|k| {
            let a = lo + (hi - lo) * k as f64 / steps as f64;
            // Overlapping the next step: no seams.
            let b = (lo + (hi - lo) * (k as f64 + 1.3) / steps as f64).min(hi);
            Rectangle::new(
                [(0.0, a), (1.0, b)],
                viridis(k as f64 / (steps - 1) as f64).filled(),
            )
        }))?;
    }
    // Below the bar: what grey means.
    let h = area.dim_in_pixel().1 as i32;
    area.draw(&Rectangle::new(
        [(12, h - 44), (30, h - 28)],
        RGBColor(200, 200, 200).filled(),
    ))?;
    area.draw(&Text::new(
        "grey: interval empty",
        (34, h - 42),
        ("sans-serif", 11).into_font(),
    ))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colour_scale_runs_from_dark_to_light() {
        let lum = |c: RGBColor| 0.3 * c.0 as f64 + 0.59 * c.1 as f64 + 0.11 * c.2 as f64;
        let l: Vec<f64> = (0..=10).map(|k| lum(viridis(k as f64 / 10.0))).collect();
        assert!(l.windows(2).all(|w| w[0] < w[1]), "{l:?}");
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }

    #[test]
    fn a_map_has_ticks_units_and_a_colour_bar() {
        let m = Map {
            title: String::new(),
            x_label: "kp",
            y_label: "kv",
            x: vec![1.0, 2.0, 3.0],
            y: vec![1.0, 2.0],
            values: vec![vec![0.1, 0.2, f64::NAN], vec![0.3, 0.4, 0.5]],
        };
        let svg = heat_map_svg(&m, "a title", "c1^max [kg/s]").unwrap();
        for needle in [
            "a title",
            "k_p [N/m]",
            "k_v [N·s/m]",
            "c1^max [kg/s]",
            "grey: interval empty",
        ] {
            assert!(svg.contains(needle), "{needle} missing");
        }
        assert_eq!(svg, heat_map_svg(&m, "a title", "c1^max [kg/s]").unwrap());
        let names: Vec<String> = files(MapKind::C2, Path::new("d"))
            .iter()
            .map(|p| p.display().to_string())
            .collect();
        assert_eq!(names.len(), 8);
        assert_eq!(names[0], "d/c2_0.csv");
    }
}
