//! Maps like Fig. 7.3 (width of the c1 interval over (k_p, k_v)) and Fig. 7.4 (width of the c2
//! interval over (k_p, k_v, k_R), as k_R slices), computed in parallel, written as CSV and as an
//! SVG heat map (plotters rectangles; labels are added as plain SVG text so that no font is needed).

use std::fmt::Write as _;

use plotters::prelude::*;
use rayon::prelude::*;
use serde::Serialize;

use crate::quantities::{Analysis, W2Variant};

/// One heat map: values[j][i] at (x[i], y[j]); NaN where the interval is empty.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Map {
    pub title: String,
    pub x_label: &'static str,
    pub y_label: &'static str,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub values: Vec<Vec<f64>>,
}

fn linspace(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n.max(2) - 1) as f64)
        .collect()
}

/// Fig. 7.3: c1^max (the width of (0, c1^max)) over k_p ∈ kp_range × k_v ∈ kv_range.
pub fn c1_map(an: &Analysis, kp_range: (f64, f64), kv_range: (f64, f64), n: usize) -> Map {
    let (x, y) = (
        linspace(kp_range.0, kp_range.1, n),
        linspace(kv_range.0, kv_range.1, n),
    );
    let values = y
        .par_iter()
        .map(|&kv| {
            x.iter()
                .map(|&kp| {
                    let mut a = *an;
                    a.gains.kp = kp;
                    a.gains.kv = kv;
                    a.c1_interval().map_or(f64::NAN, |iv| iv.upper)
                })
                .collect()
        })
        .collect();
    Map {
        title: format!("c1 interval width (6.8), psi = {}", an.params.psi),
        x_label: "kp",
        y_label: "kv",
        x,
        y,
        values,
    }
}

/// Fig. 7.4 slices: c2^max − c2^min over (k_p, k_v) for each k_R in `kr_slices`.
pub fn c2_maps(
    an: &Analysis,
    variant: W2Variant,
    kp_range: (f64, f64),
    kv_range: (f64, f64),
    kr_slices: &[f64],
    n: usize,
) -> Vec<Map> {
    kr_slices
        .iter()
        .map(|&kr| {
            let (x, y) = (
                linspace(kp_range.0, kp_range.1, n),
                linspace(kv_range.0, kv_range.1, n),
            );
            let values = y
                .par_iter()
                .map(|&kv| {
                    x.iter()
                        .map(|&kp| {
                            let mut a = *an;
                            a.gains.kp = kp;
                            a.gains.kv = kv;
                            a.gains.kr = kr;
                            a.c2_interval(variant).map_or(f64::NAN, |iv| iv.width())
                        })
                        .collect()
                })
                .collect();
            Map {
                title: format!("c2 interval width (6.9)-(6.10), {variant:?} W2, kR = {kr}"),
                x_label: "kp",
                y_label: "kv",
                x,
                y,
                values,
            }
        })
        .collect()
}

impl Map {
    /// `x,y,value` rows (empty value where the interval is empty).
    pub fn to_csv(&self) -> String {
        let mut s = format!("{},{},width\n", self.x_label, self.y_label);
        for (j, &y) in self.y.iter().enumerate() {
            for (i, &x) in self.x.iter().enumerate() {
                let v = self.values[j][i];
                let _ = if v.is_nan() {
                    writeln!(s, "{x},{y},")
                } else {
                    writeln!(s, "{x},{y},{v}")
                };
            }
        }
        s
    }

    /// SVG heat map: blue (small) → red (large), grey where empty.
    pub fn to_svg(&self) -> Result<String, String> {
        let (w, h, pad) = (640u32, 560u32, 60i32);
        let mut buf = String::new();
        let finite: Vec<f64> = self
            .values
            .iter()
            .flatten()
            .copied()
            .filter(|v| v.is_finite())
            .collect();
        let vmax = finite.iter().copied().fold(0.0, f64::max);
        let vmin = finite.iter().copied().fold(vmax, f64::min);
        {
            let root = SVGBackend::with_string(&mut buf, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let (nx, ny) = (self.x.len() as i32, self.y.len() as i32);
            let (cw, ch) = (
                (w as i32 - 2 * pad) / nx.max(1),
                (h as i32 - 2 * pad) / ny.max(1),
            );
            for j in 0..ny {
                for i in 0..nx {
                    let v = self.values[j as usize][i as usize];
                    let color = if v.is_finite() {
                        let t = if vmax > vmin {
                            (v - vmin) / (vmax - vmin)
                        } else {
                            1.0
                        };
                        RGBColor((255.0 * t) as u8, 40, (255.0 * (1.0 - t)) as u8)
                    } else {
                        RGBColor(200, 200, 200)
                    };
                    let x0 = pad + i * cw;
                    let y0 = h as i32 - pad - (j + 1) * ch;
                    root.draw(&Rectangle::new(
                        [(x0, y0), (x0 + cw, y0 + ch)],
                        color.filled(),
                    ))
                    .map_err(|e| e.to_string())?;
                }
            }
            root.present().map_err(|e| e.to_string())?;
        }
        let (x0, x1) = (self.x[0], *self.x.last().unwrap_or(&self.x[0]));
        let (y0, y1) = (self.y[0], *self.y.last().unwrap_or(&self.y[0]));
        let labels = format!(
            r#"<text x="{cx}" y="30" font-size="16" text-anchor="middle">{t}</text>
<text x="{cx}" y="{by}" font-size="14" text-anchor="middle">{xl}: {x0:.3} .. {x1:.3}</text>
<text x="20" y="{cy}" font-size="14" transform="rotate(-90 20 {cy})" text-anchor="middle">{yl}: {y0:.3} .. {y1:.3}</text>
<text x="{rx}" y="{by}" font-size="12" text-anchor="end">width: blue {vmin:.4} .. red {vmax:.4}, grey empty</text>
"#,
            cx = w / 2,
            by = h - 20,
            cy = h / 2,
            rx = w - 10,
            t = self.title,
            xl = self.x_label,
            yl = self.y_label,
        );
        let end = buf.rfind("</svg>").ok_or("plotters produced no </svg>")?;
        buf.insert_str(end, &labels);
        Ok(buf)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::thesis_analysis;

    #[test]
    fn linspace_runs_from_lo_to_hi_in_equal_steps() {
        let x = linspace(2.0, 4.0, 5);
        assert_eq!(x, vec![2.0, 2.5, 3.0, 3.5, 4.0]);
        assert_eq!(linspace(1.0, 3.0, 1), vec![1.0]);
    }

    /// The number after `name="` in an SVG element.
    fn attr(el: &str, name: &str) -> f64 {
        let key = format!(" {name}=\"");
        let i = el.find(&key).unwrap_or_else(|| panic!("{name} in {el}")) + key.len();
        el[i..].split('"').next().unwrap().parse().unwrap()
    }

    #[test]
    fn svg_cells_tile_the_plot_area_and_span_the_colour_ramp() {
        let m = Map {
            title: "t".into(),
            x_label: "x",
            y_label: "y",
            x: vec![0.0, 1.0, 2.0],
            y: vec![0.0, 1.0],
            values: vec![vec![0.0, 1.0, 2.0], vec![3.0, 4.0, 5.0]],
        };
        let svg = m.to_svg().unwrap();
        let rects: Vec<&str> = svg
            .split("<rect")
            .skip(1)
            .map(|r| r.split('>').next().unwrap())
            .collect();
        // The background and the 6 cells; the cells inside the canvas, between the paddings.
        assert_eq!(rects.len(), 7, "{svg}");
        for r in &rects[1..] {
            let (x, y, w, h) = (
                attr(r, "x"),
                attr(r, "y"),
                attr(r, "width"),
                attr(r, "height"),
            );
            assert!(
                x >= 60.0 && x + w <= 580.0 && y >= 60.0 && y + h <= 500.0,
                "{r}"
            );
            assert!(w > 100.0 && h > 100.0, "{r}");
        }
        // Lowest value blue (255·(1 − 0)), highest red (255·1), green fixed at 40.
        let low = svg.to_lowercase();
        assert!(low.contains("#0028ff") && low.contains("#ff2800"), "{svg}");
        // The ramp is linear in the value: 1 of 0…5 is a fifth of the way, (51, 40, 204).
        assert!(low.contains("#3328cc"), "{svg}");
    }

    #[test]
    fn c1_map_contains_the_thesis_point_and_renders() {
        let an = thesis_analysis();
        let m = c1_map(&an, (0.55, 1.55), (2.06, 3.06), 3);
        assert!((m.values[0][0] - an.c1_interval().unwrap().upper).abs() < 1e-15);
        let csv = m.to_csv();
        assert_eq!(csv.lines().count(), 1 + 9);
        let svg = m.to_svg().unwrap();
        assert!(
            svg.contains("<rect")
                && svg.contains("c1 interval width")
                && svg.trim_end().ends_with("</svg>")
        );
    }

    #[test]
    fn c2_map_marks_empty_intervals() {
        let an = thesis_analysis();
        let m = &c2_maps(
            &an,
            W2Variant::Printed,
            (0.55, 5.0),
            (2.06, 50.0),
            &[8.16],
            2,
        )[0];
        assert!(
            (m.values[0][0] - an.c2_interval(W2Variant::Printed).unwrap().width()).abs() < 1e-15
        );
        assert!(m.values[1][1].is_nan(), "k_v = 50 empties the c2 interval");
        assert!(m.to_csv().lines().any(|l| l.ends_with(',')));
    }
}
