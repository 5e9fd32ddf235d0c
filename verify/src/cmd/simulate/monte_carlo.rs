//! An empirical region of attraction: many seeded initial conditions flown in parallel.
//!
//! Sample i draws, from ChaCha8 seeded with the base seed on stream i (so the result does not depend
//! on the thread schedule), an attitude error angle uniform in [0, max_angle] about a uniformly
//! random axis and a position offset uniform in the ball of the given radius around p_r; v(0) = 0,
//! ω(0) = 0. Samples are flown a chunk at a time and consumed in index order, so the outputs do not
//! depend on the thread count and memory does not grow with the number of samples. A run counts as converged when at the end
//! ‖e_p‖ ≤ 0.05 m, Ψ ≤ 10⁻³ and ‖ω‖ ≤ 0.05 rad/s (and it did not diverge).

use std::path::Path;

use model::State;
use model::simulation::{Simulator, Summary};
use model::so3::exp_so3;
use nalgebra::Vector3;
use plotters::prelude::*;

use super::figures::Figures;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use crate::cmd::CliError;

/// Convergence tolerances at the final instant.
pub const CONVERGED_POSITION_ERROR: f64 = 0.05;
pub const CONVERGED_PSI: f64 = 1e-3;
pub const CONVERGED_ANGULAR_SPEED: f64 = 0.05;

/// How to sample.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Sampler {
    pub samples: usize,
    pub seed: u64,
    /// Largest attitude error angle \[deg\].
    pub max_angle_deg: f64,
    /// Radius of the ball of initial positions around p_r \[m\].
    pub radius: f64,
}

/// One sample's initial condition and outcome.
#[derive(Clone, Debug, Serialize)]
pub struct Sample {
    pub index: usize,
    pub angle_deg: f64,
    pub axis: [f64; 3],
    pub offset: [f64; 3],
    pub psi_initial: f64,
    pub position_error_initial: f64,
    pub max_psi: f64,
    pub final_position_error: f64,
    pub final_psi: f64,
    pub final_angular_speed: f64,
    pub diverged: bool,
    pub converged: bool,
}

/// Converged fraction in one bin.
#[derive(Clone, Debug, Serialize)]
pub struct Bin {
    pub variable: &'static str,
    /// The last bin is closed on the right.
    #[serde(skip)]
    last: bool,
    pub lo: f64,
    pub hi: f64,
    pub count: usize,
    pub converged: usize,
    /// converged / count; absent (JSON null, CSV empty) for an empty bin rather than NaN.
    pub fraction: Option<f64>,
}

/// The whole campaign.
#[derive(Clone, Debug, Serialize)]
pub struct MonteCarloReport {
    /// Tool version and git revision.
    pub tool: crate::report::ToolInfo,
    pub scenario: String,
    /// The base scenario every sample flies (gains, duration, control period, region 𝒟, …).
    pub base_scenario: model::simulation::Scenario,
    pub sampler: Sampler,
    pub tolerances: [f64; 3],
    pub converged_fraction: f64,
    pub bins: Vec<Bin>,
}

/// Draws the initial state of sample `index`.
pub fn initial_state(
    sim: &Simulator,
    sampler: &Sampler,
    index: usize,
) -> (State<f64>, f64, Vector3<f64>, Vector3<f64>) {
    let mut rng = ChaCha8Rng::seed_from_u64(sampler.seed);
    rng.set_stream(index as u64);
    let angle_deg = rng.random_range(0.0..=sampler.max_angle_deg);
    let axis = fuzz::sampler::direction(&mut rng);
    let r_offset = sampler.radius * rng.random_range(0.0f64..=1.0).cbrt();
    let offset = fuzz::sampler::direction(&mut rng) * r_offset;
    let s = State::at_rest(
        sim.reference.position + offset,
        exp_so3(&(axis * angle_deg.to_radians())),
    );
    (s, angle_deg, axis, offset)
}

fn outcome(
    index: usize,
    angle_deg: f64,
    axis: Vector3<f64>,
    offset: Vector3<f64>,
    s: &Summary,
) -> Sample {
    let f = &s.final_errors;
    let diverged = s.diverged_at.is_some();
    Sample {
        index,
        angle_deg,
        axis: axis.into(),
        offset: offset.into(),
        psi_initial: s.psi_initial,
        position_error_initial: s.initial_position_error,
        max_psi: s.max_psi.value,
        final_position_error: f.position_error,
        final_psi: f.psi,
        final_angular_speed: f.angular_speed,
        diverged,
        converged: !diverged
            && f.position_error <= CONVERGED_POSITION_ERROR
            && f.psi <= CONVERGED_PSI
            && f.angular_speed <= CONVERGED_ANGULAR_SPEED,
    }
}

/// Samples flown in parallel per chunk; chunks are consumed in index order, so memory is O(chunk).
const CHUNK: usize = 1024;
/// The scatter of the figure draws the first this-many samples; the density grid covers all of them.
pub const SCATTER_SAMPLES: usize = 2000;
/// Cells of the density grid over (Ψ(0), ‖e_p(0)‖).
const GRID: (usize, usize) = (50, 40);

/// Converged/total counts over a grid of (Ψ(0), ‖e_p(0)‖) cells, for the figure.
#[derive(Clone, Debug)]
pub struct Density {
    psi_hi: f64,
    radius_hi: f64,
    /// (count, converged) per cell, row-major in (Ψ, ‖e_p‖).
    cells: Vec<(usize, usize)>,
}

impl Density {
    fn new(radius: f64) -> Self {
        Density {
            psi_hi: 2.0,
            radius_hi: radius.max(1e-9) * 1.02,
            cells: vec![(0, 0); GRID.0 * GRID.1],
        }
    }

    fn cell_of(&self, psi: f64, radius: f64) -> Option<usize> {
        let i = (psi / self.psi_hi * GRID.0 as f64).floor();
        let j = (radius / self.radius_hi * GRID.1 as f64).floor();
        (i.is_finite() && j.is_finite() && i >= 0.0 && j >= 0.0).then(|| {
            let (i, j) = ((i as usize).min(GRID.0 - 1), (j as usize).min(GRID.1 - 1));
            i * GRID.1 + j
        })
    }

    fn add(&mut self, s: &Sample) {
        if let Some(c) = self.cell_of(s.psi_initial, s.position_error_initial) {
            self.cells[c].0 += 1;
            self.cells[c].1 += usize::from(s.converged);
        }
    }

    /// (Ψ range, ‖e_p‖ range, converged fraction) of every non-empty cell.
    fn filled(&self) -> impl Iterator<Item = ((f64, f64), (f64, f64), f64)> + '_ {
        let (dx, dy) = (self.psi_hi / GRID.0 as f64, self.radius_hi / GRID.1 as f64);
        self.cells
            .iter()
            .enumerate()
            .filter(|(_, c)| c.0 > 0)
            .map(move |(k, c)| {
                let (i, j) = ((k / GRID.1) as f64, (k % GRID.1) as f64);
                (
                    (i * dx, (i + 1.0) * dx),
                    (j * dy, (j + 1.0) * dy),
                    c.1 as f64 / c.0 as f64,
                )
            })
    }
}

/// What a campaign keeps in memory, independent of the number of samples: the report (with its bins),
/// the density grid and the first [`SCATTER_SAMPLES`] samples for the figure.
#[derive(Clone, Debug)]
pub struct Campaign {
    pub report: MonteCarloReport,
    pub density: Density,
    pub scatter: Vec<Sample>,
}

/// The running statistics of a campaign, fed the samples in index order: the converged count, the
/// bins, the density grid and the scatter. Integer counts only (and the first samples), so a fold
/// of the same samples gives the same campaign however they were flown (threads, shards).
pub struct Fold {
    bins: Vec<Bin>,
    density: Density,
    scatter: Vec<Sample>,
    converged: usize,
}

impl Fold {
    /// The empty statistics of `sampler`'s campaign.
    pub fn new(sampler: &Sampler) -> Self {
        let radius = sampler.radius.max(1e-9);
        let mut bins = empty_bins("psi_initial", 0.0, 2.0, 10);
        bins.extend(empty_bins("position_error_initial", 0.0, radius, 10));
        Fold {
            bins,
            density: Density::new(sampler.radius),
            scatter: Vec::new(),
            converged: 0,
        }
    }

    /// Adds the next sample (in index order).
    pub fn add(&mut self, s: &Sample) {
        self.converged += usize::from(s.converged);
        for b in self.bins.iter_mut() {
            let x = match b.variable {
                "psi_initial" => s.psi_initial,
                _ => s.position_error_initial,
            };
            b.add(x, s.converged);
        }
        self.density.add(s);
        if self.scatter.len() < SCATTER_SAMPLES {
            self.scatter.push(s.clone());
        }
    }

    /// The campaign of every sample added.
    pub fn finish(mut self, sim: &Simulator, sampler: &Sampler) -> Campaign {
        for b in self.bins.iter_mut() {
            b.fraction = (b.count > 0).then(|| b.converged as f64 / b.count as f64);
        }
        let report = MonteCarloReport {
            tool: crate::report::ToolInfo::current(),
            scenario: sim.scenario.name.clone(),
            base_scenario: sim.scenario.clone(),
            sampler: *sampler,
            tolerances: [
                CONVERGED_POSITION_ERROR,
                CONVERGED_PSI,
                CONVERGED_ANGULAR_SPEED,
            ],
            converged_fraction: self.converged as f64 / sampler.samples.max(1) as f64,
            bins: self.bins,
        };
        Campaign {
            report,
            density: self.density,
            scatter: self.scatter,
        }
    }
}

/// Flies chunk `c` (samples c·CHUNK … in index order), in parallel.
fn fly_chunk(
    sim: &Simulator,
    sampler: &Sampler,
    c: usize,
    progress: &indicatif::ProgressBar,
) -> Vec<Sample> {
    let start = c * CHUNK;
    (start..(start + CHUNK).min(sampler.samples))
        .into_par_iter()
        .map(|i| {
            let (s0, angle, axis, offset) = initial_state(sim, sampler, i);
            let summary = sim.run_from(&s0, |_| {});
            progress.inc(1);
            outcome(i, angle, axis, offset, &summary)
        })
        .collect()
}

/// The samples of `shard`'s chunks, in index order (a partial campaign for `hoverproof merge`).
pub fn shard_samples(
    sim: &Simulator,
    sampler: &Sampler,
    shard: fuzz::Shard,
    progress: &indicatif::ProgressBar,
) -> Vec<Sample> {
    (0..sampler.samples.div_ceil(CHUNK))
        .filter(|&c| shard.owns(c))
        .flat_map(|c| fly_chunk(sim, sampler, c, progress))
        .collect()
}

/// Runs the campaign (in parallel; deterministic), with `progress` ticked once per sample. Every sample
/// goes to `sink` in index order as its chunk completes (samples.csv is written this way), then is
/// folded into the bins and the figure's density grid; nothing per sample is kept beyond the scatter.
pub fn run_campaign<E>(
    sim: &Simulator,
    sampler: &Sampler,
    progress: &indicatif::ProgressBar,
    mut sink: impl FnMut(&Sample) -> Result<(), E>,
) -> Result<Campaign, E> {
    let mut fold = Fold::new(sampler);
    for c in 0..sampler.samples.div_ceil(CHUNK) {
        for s in &fly_chunk(sim, sampler, c, progress) {
            sink(s)?;
            fold.add(s);
        }
    }
    Ok(fold.finish(sim, sampler))
}

/// `count` equal bins of `variable` over [lo, hi]; the last one is closed.
fn empty_bins(variable: &'static str, lo: f64, hi: f64, count: usize) -> Vec<Bin> {
    let width = (hi - lo) / count as f64;
    (0..count)
        .map(|b| Bin {
            variable,
            lo: lo + b as f64 * width,
            hi: lo + (b + 1) as f64 * width,
            last: b + 1 == count,
            count: 0,
            converged: 0,
            fraction: None,
        })
        .collect()
}

impl Bin {
    fn add(&mut self, x: f64, converged: bool) {
        if x >= self.lo && (x < self.hi || (self.last && x <= self.hi + 1e-12)) {
            self.count += 1;
            self.converged += usize::from(converged);
        }
    }
}

/// The header of samples.csv.
pub const SAMPLES_CSV_HEADER: &str = "index,angle_deg,axis_x,axis_y,axis_z,offset_x,offset_y,offset_z,psi_initial,position_error_initial,max_psi,final_position_error,final_psi,final_angular_speed,diverged,converged";

/// One row of samples.csv.
pub fn write_sample_row(out: &mut impl std::io::Write, s: &Sample) -> std::io::Result<()> {
    writeln!(
        out,
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
        s.index,
        s.angle_deg,
        s.axis[0],
        s.axis[1],
        s.axis[2],
        s.offset[0],
        s.offset[1],
        s.offset[2],
        s.psi_initial,
        s.position_error_initial,
        s.max_psi,
        s.final_position_error,
        s.final_psi,
        s.final_angular_speed,
        u8::from(s.diverged),
        u8::from(s.converged)
    )
}

/// Reads back a row of samples.csv (Rust prints each f64 in the shortest form that parses back to
/// the same value, so this is exact).
pub fn parse_sample_row(line: &str) -> Option<Sample> {
    let f: Vec<&str> = line.trim_end().split(',').collect();
    if f.len() != 16 {
        return None;
    }
    let x = |i: usize| f[i].parse::<f64>().ok();
    let b = |i: usize| match f[i] {
        "0" => Some(false),
        "1" => Some(true),
        _ => None,
    };
    Some(Sample {
        index: f[0].parse().ok()?,
        angle_deg: x(1)?,
        axis: [x(2)?, x(3)?, x(4)?],
        offset: [x(5)?, x(6)?, x(7)?],
        psi_initial: x(8)?,
        position_error_initial: x(9)?,
        max_psi: x(10)?,
        final_position_error: x(11)?,
        final_psi: x(12)?,
        final_angular_speed: x(13)?,
        diverged: b(14)?,
        converged: b(15)?,
    })
}

/// Runs the campaign and writes samples.csv (streamed as the samples complete),
/// region_of_attraction.csv, monte_carlo.json and region_of_attraction.svg into `dir`.
pub fn run_and_write(
    dir: &Path,
    sim: &Simulator,
    sampler: &Sampler,
    progress: &indicatif::ProgressBar,
    figures: Figures,
) -> Result<MonteCarloReport, CliError> {
    use crate::cmd::output::write_atomic_with;
    use std::io::Write;
    let path = dir.join("samples.csv");
    // Streamed into a temporary file renamed over samples.csv at the end (cmd::output).
    let mut finished = None;
    write_atomic_with(&path, |out| {
        writeln!(out, "{SAMPLES_CSV_HEADER}")?;
        finished = Some(run_campaign(sim, sampler, progress, |s| {
            write_sample_row(out, s)
        })?);
        Ok(())
    })?;
    let campaign = finished.expect("the campaign ran");
    write_summaries(dir, &campaign, figures)?;
    Ok(campaign.report)
}

/// Writes samples.csv from `samples` (index order) and the summaries of `campaign` into `dir`.
pub fn write_all(
    dir: &Path,
    samples: &[Sample],
    campaign: &Campaign,
    figures: Figures,
) -> Result<(), CliError> {
    use crate::cmd::output::write_atomic_with;
    use std::io::Write;
    write_atomic_with(&dir.join("samples.csv"), |out| {
        writeln!(out, "{SAMPLES_CSV_HEADER}")?;
        for s in samples {
            write_sample_row(out, s)?;
        }
        Ok(())
    })?;
    write_summaries(dir, campaign, figures)
}

/// region_of_attraction.csv, monte_carlo.json and (with `figures`) region_of_attraction.svg.
fn write_summaries(dir: &Path, campaign: &Campaign, figures: Figures) -> Result<(), CliError> {
    use crate::cmd::output::write_atomic;
    let report = &campaign.report;
    let mut csv = String::from("variable,lo,hi,count,converged,fraction\n");
    for b in &report.bins {
        csv.push_str(&format!(
            "{},{},{},{},{},{}\n",
            b.variable,
            b.lo,
            b.hi,
            b.count,
            b.converged,
            b.fraction.map_or(String::new(), |f| f.to_string())
        ));
    }
    write_atomic(&dir.join("region_of_attraction.csv"), csv.as_bytes())?;
    write_atomic(
        &dir.join("monte_carlo.json"),
        serde_json::to_string_pretty(report)
            .expect("serialises")
            .as_bytes(),
    )?;
    if figures == Figures::Skip {
        return Ok(());
    }
    let path = dir.join("region_of_attraction.svg");
    let mut svg = String::new();
    plot(&mut svg, campaign).map_err(|e| CliError::Io {
        path: path.display().to_string(),
        message: format!("drawing failed: {e}"),
    })?;
    // Drawn to memory, then written atomically like every other file (cmd::output).
    write_atomic(&path, svg.as_bytes())
}

fn plot(svg: &mut String, campaign: &Campaign) -> Result<(), Box<dyn std::error::Error>> {
    let report = &campaign.report;
    let root = SVGBackend::with_string(svg, (1100, 900)).into_drawing_area();
    root.fill(&WHITE)?;
    let title = format!(
        "Empirical region of attraction — {} samples, converged {:.1} % (scenario {})",
        report.sampler.samples,
        100.0 * report.converged_fraction,
        report.scenario
    );
    let root = root.titled(&title, ("sans-serif", 22))?;
    let (top, bottom) = root.split_vertically(520);
    let radius = report.sampler.radius.max(1e-9);
    let mut chart = ChartBuilder::on(&top)
        .caption(
            format!(
                "initial conditions: green converged, red not (cells: all samples; points: the first {SCATTER_SAMPLES})"
            ),
            ("sans-serif", 17),
        )
        .margin(12)
        .x_label_area_size(42)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..2.0, 0.0..radius * 1.02)?;
    chart
        .configure_mesh()
        .x_desc("Ψ(R(0), R_d(0)) [-]")
        .y_desc("‖e_p(0)‖ [m]")
        .draw()?;
    let (good, bad) = (RGBColor(44, 160, 44), RGBColor(214, 39, 40));
    // Every sample through the density grid (cell shade: converged fraction, red 0 → green 1), then the
    // first samples as points: the figure costs the same memory for 10³ and 10⁶ samples.
    chart.draw_series(campaign.density.filled().map(|((x0, x1), (y0, y1), f)| {
        let mix = |a: u8, b: u8| (f64::from(a) * (1.0 - f) + f64::from(b) * f).round() as u8;
        let c = RGBColor(mix(bad.0, good.0), mix(bad.1, good.1), mix(bad.2, good.2));
        Rectangle::new([(x0, y0), (x1, y1)], c.mix(0.35).filled())
    }))?;
    chart.draw_series(campaign.scatter.iter().map(|s| {
        let c = if s.converged { good } else { bad };
        Circle::new((s.psi_initial, s.position_error_initial), 3, c.filled())
    }))?;
    chart.draw_series(DashedLineSeries::new(
        [(1.0, 0.0), (1.0, radius)],
        6,
        4,
        BLACK.mix(0.6).stroke_width(1),
    ))?;
    let areas = bottom.split_evenly((1, 2));
    for (area, variable, x_desc, hi) in [
        (&areas[0], "psi_initial", "Ψ(0) [-]", 2.0),
        (&areas[1], "position_error_initial", "‖e_p(0)‖ [m]", radius),
    ] {
        let mut chart = ChartBuilder::on(area)
            .caption("converged fraction per bin", ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(42)
            .y_label_area_size(56)
            .build_cartesian_2d(0.0..hi, 0.0..1.05)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc("fraction [-]")
            .draw()?;
        let bins: Vec<&Bin> = report
            .bins
            .iter()
            .filter(|b| b.variable == variable)
            .collect();
        chart.draw_series(bins.iter().filter_map(|b| b.fraction.map(|f| (b, f))).map(
            |(b, f)| {
                Rectangle::new(
                    [(b.lo, 0.0), (b.hi, f)],
                    RGBColor(31, 119, 180).mix(0.6).filled(),
                )
            },
        ))?;
    }
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use model::simulation::Scenario;

    /// Across a chunk boundary and past the scatter cap: samples reach the sink once each, in index
    /// order; the streamed bins and the density grid count every sample, as a recount from the sink does.
    #[test]
    fn streaming_counts_every_sample_once_in_order() {
        let mut sc = Scenario::builtin("7.3.3").unwrap();
        sc.duration = 0.02;
        let sim = Simulator::new(&sc).unwrap();
        let n = CHUNK + SCATTER_SAMPLES / 2 + 7;
        let sampler = Sampler {
            samples: n,
            seed: 11,
            max_angle_deg: 180.0,
            radius: 1.5,
        };
        let mut seen = Vec::new();
        let c = run_campaign(&sim, &sampler, &indicatif::ProgressBar::hidden(), |s| {
            seen.push(s.clone());
            Ok::<(), ()>(())
        })
        .unwrap();
        assert!(seen.iter().enumerate().all(|(i, s)| s.index == i));
        assert_eq!(seen.len(), n);
        assert_eq!(c.scatter.len(), SCATTER_SAMPLES.min(n));
        assert!(c.scatter.iter().zip(&seen).all(|(a, b)| a.index == b.index));
        assert_eq!(c.density.cells.iter().map(|c| c.0).sum::<usize>(), n);
        for variable in ["psi_initial", "position_error_initial"] {
            let bins: Vec<&Bin> = c
                .report
                .bins
                .iter()
                .filter(|b| b.variable == variable)
                .collect();
            assert_eq!(bins.iter().map(|b| b.count).sum::<usize>(), n, "{variable}");
            for b in bins {
                let mut recount = b.clone();
                (recount.count, recount.converged) = (0, 0);
                for s in &seen {
                    let x = if variable == "psi_initial" {
                        s.psi_initial
                    } else {
                        s.position_error_initial
                    };
                    recount.add(x, s.converged);
                }
                assert_eq!((b.count, b.converged), (recount.count, recount.converged));
            }
        }
        let converged = seen.iter().filter(|s| s.converged).count();
        assert_eq!(c.report.converged_fraction, converged as f64 / n as f64);
    }
}
