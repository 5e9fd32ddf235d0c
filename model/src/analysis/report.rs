//! The serialisable form of an [`Analysis`]: what `hoverproof classify --json` prints.
//!
//! Plain numbers and arrays only (no nalgebra storage layout), documented field by field in
//! `docs/classify-json.md`. Numbers are rounded to 10 significant digits and magnitudes below 1e-14
//! are written as 0, so that floating-point noise (an F2 B2 entry of 1e-17, say) neither clutters the
//! report nor makes it differ between machines; the rank evidence keeps relative values. An infinite
//! or undefined value is `null`.

use serde::Serialize;

use super::Analysis;
use super::failures::FailureRow;
use super::hover::{HoverSolution, LpVerdict};
use super::rank::RankDecision;
use crate::allocation::RANK_RTOL;
use crate::analysis::rank::{DIRTY_ZERO_RTOL, NEAR_DEGENERATE_RTOL};
use nalgebra::DMatrix;

/// Rounds to 10 significant digits, flushing |x| < 1e-14 to 0; non-finite becomes None (`null`).
pub fn clean(x: f64) -> Option<f64> {
    if !x.is_finite() {
        return None;
    }
    if x.abs() < 1e-14 {
        return Some(0.0);
    }
    let digits = 10 - 1 - x.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits);
    Some((x * scale).round() / scale)
}

fn cleaned(x: f64) -> f64 {
    clean(x).unwrap_or(f64::NAN)
}

fn rows(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.row_iter()
        .map(|r| r.iter().map(|&v| cleaned(v)).collect())
        .collect()
}

fn columns(m: &DMatrix<f64>) -> Vec<Vec<f64>> {
    m.column_iter()
        .map(|c| c.iter().map(|&v| cleaned(v)).collect())
        .collect()
}

fn vector(v: &[f64]) -> Vec<f64> {
    v.iter().map(|&x| cleaned(x)).collect()
}

/// A rank decision.
#[derive(Clone, Debug, Serialize)]
pub struct RankReport {
    pub rank: usize,
    pub singular_values: Vec<f64>,
    pub reference: f64,
    pub tolerance: f64,
    pub smallest_kept_relative: Option<f64>,
    pub largest_dropped_relative: Option<f64>,
    /// σ_r/σ_{r+1}; null when infinite (nothing dropped, or the dropped value is exactly 0) or rank 0.
    pub gap: Option<f64>,
    pub near_degenerate: bool,
}

impl From<&RankDecision> for RankReport {
    fn from(d: &RankDecision) -> Self {
        RankReport {
            rank: d.rank,
            singular_values: vector(&d.singular_values),
            reference: cleaned(d.reference),
            tolerance: cleaned(d.tolerance),
            // Relative values are kept unflushed: they are the evidence for the decision.
            smallest_kept_relative: d.smallest_kept.map(round_only),
            largest_dropped_relative: d.largest_dropped.map(round_only),
            gap: d.gap().and_then(|g| g.is_finite().then(|| round_only(g))),
            near_degenerate: d.near_degenerate,
        }
    }
}

fn round_only(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let digits = 10 - 1 - x.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits);
    if scale.is_finite() {
        (x * scale).round() / scale
    } else {
        x
    }
}

/// A force subspace.
#[derive(Clone, Debug, Serialize)]
pub struct SubspaceReport {
    pub dim: usize,
    /// Orthonormal basis vectors (each a 3-vector).
    pub basis: Vec<Vec<f64>>,
    pub decision: RankReport,
}

/// Def. 3.1/3.2.
#[derive(Clone, Debug, Serialize)]
pub struct ClassificationReport {
    /// "FC", "PC" or "FD".
    pub coupling: String,
    /// "none", "SD1", "SD2" or "D3".
    pub decoupling: String,
    pub d1: bool,
    pub d2: bool,
    pub d3: bool,
    /// The Table 3.1 cell, e.g. "PC & SD1".
    pub table_3_1: String,
    pub reason: String,
}

/// One condition of Ch. 4.
#[derive(Clone, Debug, Serialize)]
pub struct ConditionReport {
    /// The thesis label, e.g. "(4.3)".
    pub label: String,
    pub statement: String,
    pub met: bool,
    /// The number that decided it, when there is one (LP optimum, margin, rank, count).
    pub value: Option<f64>,
    /// How it was decided.
    pub method: String,
}

/// The hover point.
#[derive(Clone, Debug, Serialize)]
pub struct HoverReport {
    pub b_hat: Vec<f64>,
    pub d_star: Vec<f64>,
    pub delta: f64,
    pub hover_input: Vec<f64>,
    /// Thrust per rotor c_f,i u_i [N].
    pub hover_thrust: Vec<f64>,
    pub margin: f64,
    pub margin_fraction: f64,
    pub limiting_rotor: usize,
    pub within_limits: bool,
    pub in_margin_set: bool,
    pub kernel_dim: usize,
    pub free_dim: usize,
    pub directions_tried: usize,
    pub residual: f64,
}

/// Everything `classify --json` prints for one platform.
#[derive(Clone, Debug, Serialize)]
pub struct AnalysisReport {
    pub platform: String,
    /// Number of rotors of the analysed (controllable) platform, |𝒞|.
    pub n: usize,
    pub failed: Vec<usize>,
    pub controllable: Vec<usize>,
    pub mass: f64,
    pub gravity: f64,
    /// The tolerances used, stated.
    pub tolerances: Tolerances,
    /// F1, F2 and F = [F1; F2] as lists of rows.
    pub f1: Vec<Vec<f64>>,
    pub f2: Vec<Vec<f64>>,
    pub f: Vec<Vec<f64>>,
    pub rank_f1: RankReport,
    pub rank_f2: RankReport,
    pub rank_f: RankReport,
    /// T = [A2 B2] (3.2) as rows; A2 has rank F2 columns.
    pub t: Vec<Vec<f64>>,
    pub a2_columns: usize,
    pub force_space: SubspaceReport,
    pub spurious_force_space: SubspaceReport,
    pub free_force_space: SubspaceReport,
    pub spurious_outside_free: f64,
    pub gamma: Option<f64>,
    pub classification: Option<ClassificationReport>,
    pub caveats: Vec<String>,
    pub near_degenerate: bool,
    pub conditions: Vec<ConditionReport>,
    pub statically_hoverable: bool,
    pub definition_4_4: bool,
    /// Sec. 4.1's saturation prerequisite: the hover input lies within the thrust limits.
    pub within_thrust_limits: bool,
    pub hover: Option<HoverReport>,
}

/// The stated tolerances.
#[derive(Clone, Debug, Serialize)]
pub struct Tolerances {
    pub rank_rtol: f64,
    pub near_degenerate_rtol: f64,
    pub dirty_zero_rtol: f64,
    pub lp_decision_tol: f64,
}

/// One line of a failure table.
#[derive(Clone, Debug, Serialize)]
pub struct FailureReport {
    pub failed: Vec<usize>,
    pub controllable_rotors: usize,
    pub rank_f1: usize,
    pub rank_f2: usize,
    pub rank_f: usize,
    pub dim_force_space: usize,
    pub dim_spurious: usize,
    pub dim_free: usize,
    /// Table 3.1 cell or "n/a (rank F2 < 3)".
    pub class: String,
    /// (4.3) verdict and t*.
    pub positive_kernel: bool,
    pub positive_kernel_t: Option<f64>,
    pub kernel_thrust: bool,
    pub margin: Option<f64>,
    pub statically_hoverable: bool,
    pub d_star: Option<Vec<f64>>,
    pub near_degenerate: bool,
}

fn cell_name(c: super::TableCell) -> &'static str {
    use super::TableCell::*;
    match c {
        Fc => "FC",
        PcSd1 => "PC & SD1",
        PcSd2 => "PC & SD2",
        FdSd1 => "FD & SD1",
        FdSd2 => "FD & SD2",
        D3Fd => "D3 (FD)",
        NotApplicable => "N/A",
    }
}

fn lp_value(v: &LpVerdict) -> Option<f64> {
    v.value.and_then(clean)
}

fn lp_method(v: &LpVerdict, what: &str) -> String {
    match &v.solver_failure {
        Some(f) => format!("{what}; solver did not conclude ({f}): verdict unknown"),
        None => what.to_string(),
    }
}

fn hover_report(s: &HoverSolution, a: &Analysis) -> HoverReport {
    HoverReport {
        b_hat: vector(s.b_hat.as_slice()),
        d_star: vector(s.d_star.as_slice()),
        delta: cleaned(s.delta),
        hover_input: vector(s.hover_input.as_slice()),
        hover_thrust: s
            .hover_input
            .iter()
            .zip(&a.platform.rotors)
            .map(|(u, r)| cleaned(u * r.thrust_coefficient))
            .collect(),
        margin: cleaned(s.margin),
        margin_fraction: s.margin_fraction,
        limiting_rotor: a.controllable[s.limiting_rotor - 1],
        within_limits: s.within_limits,
        in_margin_set: s.in_margin_set,
        kernel_dim: s.kernel_dim,
        free_dim: s.free_dim,
        directions_tried: s.directions_tried,
        // The residual is the measure of exactness: rounded, never flushed.
        residual: round_only(s.residual),
    }
}

impl AnalysisReport {
    /// The report of one analysis.
    pub fn new(a: &Analysis) -> Self {
        let s = &a.structure;
        let h = &a.hover;
        let sub = |x: &super::ForceSubspace| SubspaceReport {
            dim: x.dim(),
            basis: columns(&x.basis),
            decision: (&x.decision).into(),
        };
        let margin = h.solution.as_ref().map(|x| x.margin);
        let conditions = vec![
            ConditionReport {
                label: "Prop 4.4".into(),
                statement: "|𝒞| ≥ 4 controllable rotors (necessary)".into(),
                met: h.enough_rotors,
                value: Some(h.controllable_rotors as f64),
                method: "count".into(),
            },
            ConditionReport {
                label: "Prop 4.2.1 / (3.1)".into(),
                statement: "rank F2 = 3".into(),
                met: h.rank_f2_full,
                value: Some(s.f2.rank as f64),
                method: format!("SVD, tolerance {RANK_RTOL:e} × σ_max(F2)"),
            },
            ConditionReport {
                label: "(4.3)".into(),
                statement: "∃u ∈ 𝒰₊ (all u_i > 0) with F2 u = 0".into(),
                met: h.positive_kernel.holds,
                value: lp_value(&h.positive_kernel),
                method: lp_method(
                    &h.positive_kernel,
                    "LP max t s.t. F2 u = 0, Σu = 1, u_i ≥ t (clarabel); holds iff t* > 0, certified by the projected point",
                ),
            },
            ConditionReport {
                label: "(4.2) Def. 4.2".into(),
                statement: "every control moment is realisable with u ≥ 0".into(),
                met: h.any_moment.holds,
                value: lp_value(&h.any_moment),
                method: lp_method(
                    &h.any_moment,
                    "six LP feasibility problems F2 u = ±e_j, u ≥ 0 (clarabel)",
                ),
            },
            ConditionReport {
                label: "Prop 4.2.2.1 / (4.6)".into(),
                statement: "∃b̂ ∈ ker F2 with F1 b̂ ≠ 0 (dim 𝔉_B ≥ 1)".into(),
                met: h.kernel_thrust,
                value: Some(s.free_force_space.dim() as f64),
                method: "rank of F1 B2 relative to σ_max(F1)".into(),
            },
            ConditionReport {
                label: "(4.5) ⇔ (4.4) Def. 4.3".into(),
                statement: "∃u ≥ 0 with F2 u = 0 and F1 u ≠ 0".into(),
                met: h.nonnegative_kernel_thrust.holds,
                value: lp_value(&h.nonnegative_kernel_thrust),
                method: lp_method(
                    &h.nonnegative_kernel_thrust,
                    "LPs max ±e_jᵀF1u/σ_max(F1) s.t. F2 u = 0, u ≥ 0, Σu = 1 (clarabel)",
                ),
            },
            ConditionReport {
                label: "Sec. 4.1 𝒰 (limits)".into(),
                statement: match &h.thrust_limits {
                    Some(l) => format!("δ b̂ within the thrust limits: {}", l.describe()),
                    None => "δ b̂ within the thrust limits (no hover point)".into(),
                },
                met: h.thrust_limits.as_ref().is_some_and(|l| l.within),
                value: h.thrust_limits.as_ref().and_then(|l| clean(l.thrust)),
                method: "hover thrust c_f,i u_i of the margin-maximising hover input against [thrust_min, thrust_max] [N]".into(),
            },
            ConditionReport {
                label: "Prop 4.2.2.2 / (4.8)".into(),
                statement: format!(
                    "δ b̂ ∈ ℋ: every rotor at least {}% of its range from its limits",
                    a.options.margin_fraction * 100.0
                ),
                met: h.in_margin_set,
                value: margin.and_then(clean),
                method: "margin-maximising hover LP over thrust directions in 𝔉_B".into(),
            },
        ];
        AnalysisReport {
            platform: a.platform.name.clone(),
            n: a.platform.n(),
            failed: a.failed.clone(),
            controllable: a.controllable.clone(),
            mass: a.platform.mass,
            gravity: a.platform.gravity,
            tolerances: Tolerances {
                rank_rtol: RANK_RTOL,
                near_degenerate_rtol: NEAR_DEGENERATE_RTOL,
                dirty_zero_rtol: DIRTY_ZERO_RTOL,
                lp_decision_tol: super::hover::LP_DECISION_TOL,
            },
            f1: rows(&a.allocation.f1),
            f2: rows(&a.allocation.f2),
            f: rows(&a.allocation.f()),
            rank_f1: (&s.f1).into(),
            rank_f2: (&s.f2).into(),
            rank_f: (&s.f).into(),
            t: rows(&s.t()),
            a2_columns: s.a2.ncols(),
            force_space: sub(&s.force_space),
            spurious_force_space: sub(&s.spurious_force_space),
            free_force_space: sub(&s.free_force_space),
            spurious_outside_free: cleaned(s.spurious_outside_free),
            gamma: s.gamma.and_then(clean),
            classification: s.classification.as_ref().map(|c| ClassificationReport {
                coupling: c.coupling.abbreviation().into(),
                decoupling: c.decoupling.abbreviation().into(),
                d1: c.decoupling.d1(),
                d2: c.decoupling.d2(),
                d3: c.decoupling.d3(),
                table_3_1: cell_name(c.cell).into(),
                reason: c.reason.clone(),
            }),
            caveats: s.caveats.clone(),
            near_degenerate: a.near_degenerate(),
            conditions,
            statically_hoverable: h.statically_hoverable,
            definition_4_4: h.definition_4_4,
            within_thrust_limits: h.thrust_limits.as_ref().is_some_and(|l| l.within),
            hover: h.solution.as_ref().map(|x| hover_report(x, a)),
        }
    }
}

impl FailureReport {
    /// The table line of one failure set.
    pub fn new(row: &FailureRow) -> Self {
        let a = &row.analysis;
        let s = &a.structure;
        let h = &a.hover;
        FailureReport {
            failed: row.failed.clone(),
            controllable_rotors: h.controllable_rotors,
            rank_f1: s.f1.rank,
            rank_f2: s.f2.rank,
            rank_f: s.f.rank,
            dim_force_space: s.force_space.dim(),
            dim_spurious: s.spurious_force_space.dim(),
            dim_free: s.free_force_space.dim(),
            class: s
                .classification
                .as_ref()
                .map_or("n/a (rank F2 < 3)".to_string(), |c| {
                    cell_name(c.cell).to_string()
                }),
            positive_kernel: h.positive_kernel.holds,
            positive_kernel_t: lp_value(&h.positive_kernel),
            kernel_thrust: h.kernel_thrust,
            margin: h.solution.as_ref().and_then(|x| clean(x.margin)),
            statically_hoverable: h.statically_hoverable,
            d_star: h.solution.as_ref().map(|x| vector(x.d_star.as_slice())),
            near_degenerate: a.near_degenerate(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clean_rounds_and_flushes() {
        assert_eq!(clean(1.234_567_890_123), Some(1.234_567_89));
        assert_eq!(clean(3e-17), Some(0.0));
        assert_eq!(clean(f64::INFINITY), None);
        assert_eq!(clean(-1_500.000_000_000_2), Some(-1500.0));
    }

    use crate::analysis::{Analysis, InputLimits};
    use crate::platform::Platform;

    /// The report's hover vectors are the analysis's, rounded by `clean` (n entries of u, three of
    /// d*), and its Table 3.1 cell is one of the table's names, not an empty string.
    #[test]
    fn the_report_carries_the_hover_vectors_and_the_table_cell() {
        let names = [
            "FC", "PC & SD1", "PC & SD2", "FD & SD1", "FD & SD2", "D3 (FD)", "N/A",
        ];
        let y = include_str!("../../../examples/platforms/y_hexarotor.toml");
        for p in [
            Platform::thesis_quadrotor(),
            Platform::from_toml(y).unwrap(),
        ] {
            let a = Analysis::of(&p);
            let r = AnalysisReport::new(&a);
            let cell = &r.classification.as_ref().unwrap().table_3_1;
            assert!(names.contains(&cell.as_str()), "{}: {cell:?}", p.name);
            let s = a.hover.solution.as_ref().unwrap();
            let h = r.hover.as_ref().unwrap();
            let close = |x: &[f64], y: &[f64]| {
                x.len() == y.len()
                    && x.iter()
                        .zip(y)
                        .all(|(a, b)| (a - b).abs() <= 1e-9 * b.abs() + 1e-14)
            };
            assert!(
                close(&h.hover_input, s.hover_input.as_slice()),
                "{}",
                p.name
            );
            assert!(close(&h.d_star, s.d_star.as_slice()), "{}", p.name);
            assert!(close(&h.b_hat, s.b_hat.as_slice()), "{}", p.name);
            // (2.3): rotor i's thrust is c_f,i u_i.
            let thrust: Vec<f64> = s
                .hover_input
                .iter()
                .zip(&p.rotors)
                .map(|(u, r)| r.thrust_coefficient * u)
                .collect();
            assert!(close(&h.hover_thrust, &thrust), "{}", p.name);
        }
    }

    /// Each LP-decided condition of Ch. 4 names its LP and its solver in the report (a referee must
    /// be able to tell an LP verdict from a linear-algebra one).
    #[test]
    fn the_lp_conditions_name_their_lp_and_solver() {
        let r = AnalysisReport::new(&Analysis::of(&Platform::thesis_quadrotor()));
        for label in ["(4.3)", "(4.2) Def. 4.2", "(4.5) ⇔ (4.4) Def. 4.3"] {
            let c = r.conditions.iter().find(|c| c.label == label).unwrap();
            assert!(
                c.method.contains("LP") && c.method.contains("clarabel"),
                "{label}: {:?}",
                c.method
            );
        }
    }

    /// `round_only` rounds to the 10 significant digits of `clean` but never flushes to 0.
    #[test]
    fn round_only_rounds_without_flushing() {
        assert_eq!(round_only(1.234_567_890_123), 1.234_567_89);
        assert_eq!(round_only(-1_500.000_000_000_2), -1500.0);
        assert!((round_only(3e-17) / 3e-17 - 1.0).abs() < 1e-12);
        assert_eq!(clean(3e-17), Some(0.0));
    }

    /// The thesis quadrotor's report: F row by row as printed in (7.3) (its first moment column
    /// (−0.0008, −0.0029, −0.0042)), the force-space basis as unit columns of ℝ³, and the relative
    /// rank evidence of F rounded, not replaced.
    #[test]
    fn thesis_report_keeps_the_matrices_and_the_rank_evidence() {
        let a = Analysis::of(&Platform::thesis_quadrotor());
        let r = AnalysisReport::new(&a);
        assert_eq!((r.f.len(), r.f[0].len()), (6, 4));
        let column: Vec<f64> = (3..6).map(|i| (r.f[i][0] * 1e4).round() / 1e4).collect();
        assert_eq!(column, vec![-0.0008, -0.0029, -0.0042]);
        assert_eq!(r.force_space.basis.len(), r.force_space.dim);
        for c in &r.force_space.basis {
            assert_eq!(c.len(), 3);
            let norm = c.iter().map(|x| x * x).sum::<f64>().sqrt();
            assert!((norm - 1.0).abs() < 1e-8, "{c:?}");
        }
        let exact = a.structure.f.smallest_kept.unwrap();
        let reported = r.rank_f.smallest_kept_relative.unwrap();
        assert!(
            exact < 0.9 && (reported - exact).abs() <= 1e-9 * exact,
            "{reported} vs {exact}"
        );
    }

    /// (4.3) holds on the thesis quadrotor (b̂ = ½𝟙 > 0): the report gives its positive LP value; and
    /// the limiting rotor is the lowest-numbered one whose hover input attains the margin.
    #[test]
    fn thesis_report_gives_the_lp_value_and_the_limiting_rotor() {
        for failed in [vec![], vec![2]] {
            let p = if failed.is_empty() {
                Platform::thesis_quadrotor()
            } else {
                let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join("../examples/platforms/y_hexarotor.toml");
                Platform::from_file(&path).unwrap()
            };
            let a = Analysis::with_failures(&p, &failed, &Default::default()).unwrap();
            let r = AnalysisReport::new(&a);
            let c = r.conditions.iter().find(|c| c.label == "(4.3)").unwrap();
            assert!(c.met && c.value.unwrap() > 0.0, "{c:?}");
            let s = a.hover.solution.as_ref().unwrap();
            let h = r.hover.as_ref().unwrap();
            let limits = InputLimits::of(&a.platform);
            let distance = |i: usize| {
                (s.hover_input[i] - limits.lower[i]).min(limits.upper[i] - s.hover_input[i])
                    / limits.scale[i]
            };
            // The reported rotor, in the original numbering, is controllable rotor j.
            let j = a
                .controllable
                .iter()
                .position(|&k| k == h.limiting_rotor)
                .unwrap();
            let tie = 1e-9 * s.margin.abs().max(1.0);
            assert!((distance(j) - s.margin).abs() <= tie, "{failed:?}");
            assert!((0..j).all(|i| distance(i) > s.margin + tie), "{failed:?}");
        }
    }
}
