//! The conditions of Prop 6.1 and App. E: the c1 interval (6.8)/(E.1)–(E.2), the c2 interval
//! (6.9)–(6.10)/(E.3)–(E.10), the final condition (6.11), and the single block criterion of
//! Sec. 8.2 (i).

use nalgebra::{Matrix2, Matrix4};
use serde::Serialize;

use crate::linalg::{lambda_min2, lambda_min4, operator_norm2};
use crate::quantities::{Analysis, W2Variant};

/// (6.8): the three upper bounds on c1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum C1Bound {
    /// (E.1): √(m k_p), from M11, M12 ≻ 0.
    SqrtMassKp,
    /// (E.2): k_v(1 − e_R^max), from W1[1,1] > 0.
    VelocityDiagonal,
    /// (E.2): 4 k_p k_v m (1 − e_R^max)² / (k_v²(1 + e_R^max)² + 4 k_p m (1 − e_R^max)), from det W1 > 0.
    DetW1,
}

/// (6.8): admissible c1 ∈ (0, upper).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct C1Interval {
    /// c1^max.
    pub upper: f64,
    /// Which bound is active.
    pub active: C1Bound,
    /// All three bounds, in the order of (6.8).
    pub bounds: [(C1Bound, f64); 3],
}

/// Why no c1 is admissible.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum C1Empty {
    /// The smallest bound of (6.8) is ≤ 0 (only possible at e_R^max ≥ 1, i.e. ψ ≥ 1).
    NonPositiveUpperBound { bound: C1Bound, value: f64 },
}

/// (6.9), (6.10), (E.4): the bounds on c2.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum C2Bound {
    /// (E.3): √(λ_min(J) k_R), from M21 ≻ 0.
    SqrtJminKr,
    /// (E.4): √(λ_max(J) k_R 2/(2 − ψ)), from M22 ≻ 0 (dropped from (6.9) as never active).
    SqrtM22,
    /// (E.5): k_ω / (1 + k_v γ α (β + k_ω)), from W2[1,1] > 0.
    AngularDiagonal,
    /// (E.10): c_{2,+} = (B + √Δ)/(2A).
    RootPlus,
    /// (E.5): b/a, from W2[0,0] > 0 (k_v λ_max(J) α (mg + k_R γ) for the printed W2).
    AttitudeDiagonal,
    /// (E.10): c_{2,−} = (B − √Δ)/(2A).
    RootMinus,
}

/// (E.6): the coefficients of det W2 = −A c2² + B c2 − C and its roots.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct DetW2Quadratic {
    pub a: f64,
    pub b: f64,
    pub c: f64,
    /// Δ = B² − 4AC.
    pub discriminant: f64,
    /// c_{2,−}, c_{2,+} when Δ > 0.
    pub roots: Option<(f64, f64)>,
}

/// (6.9), (6.10): admissible c2 ∈ (lower, upper).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct C2Interval {
    pub lower: f64,
    pub lower_active: C2Bound,
    pub upper: f64,
    pub upper_active: C2Bound,
    pub quadratic: DetW2Quadratic,
}

impl C2Interval {
    /// c2^max − c2^min.
    pub fn width(&self) -> f64 {
        self.upper - self.lower
    }
}

/// Why no c2 is admissible (Remark 6 and the crossing of (6.9) and (6.10)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum C2Empty {
    /// Δ ≤ 0: det W2 ≤ 0 for every c2 (Remark 6).
    DiscriminantNonPositive { discriminant: f64 },
    /// B ≤ 0: both roots are ≤ 0 (Remark 6).
    RootsNotPositive { b: f64 },
    /// max of (6.10) ≥ min of (6.9).
    BoundsCross {
        lower: f64,
        lower_active: C2Bound,
        upper: f64,
        upper_active: C2Bound,
    },
}

/// (6.11) at a given (c1, c2): ‖W̃‖² < 4 λ_min(W1) λ_min(W2), with W1, W2 ≻ 0 required for the
/// Sec. 6.5 argument.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct FinalCondition {
    pub lambda_min_w1: f64,
    pub lambda_min_w2: f64,
    pub w_tilde_norm: f64,
    /// 4 λ_min(W1) λ_min(W2) − ‖W̃‖².
    pub margin: f64,
    /// λ_min of the Sec. 6.5 matrix Q = [[λ_min W1, −‖W̃‖/2], [·, λ_min W2]] (> 0 iff (6.11) with W1, W2 ≻ 0).
    pub lambda_min_q: f64,
    pub holds: bool,
}

/// Sec. 8.2 (i): M = [[W1, −W̃/2], [−W̃ᵀ/2, W2]] ≻ 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BlockCriterion {
    pub lambda_min: f64,
    pub holds: bool,
}

fn min_by_value<T: Copy>(items: &[(T, f64)]) -> (T, f64) {
    *items
        .iter()
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("non-empty")
}

fn max_by_value<T: Copy>(items: &[(T, f64)]) -> (T, f64) {
    *items
        .iter()
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .expect("non-empty")
}

impl Analysis {
    /// (6.8), (E.1), (E.2): the c1 interval.
    pub fn c1_interval(&self) -> Result<C1Interval, C1Empty> {
        let (m, kp, kv, e) = (
            self.plant.mass,
            self.gains.kp,
            self.gains.kv,
            self.attitude_error_max(),
        );
        let bounds = [
            (C1Bound::SqrtMassKp, (m * kp).sqrt()),
            (C1Bound::VelocityDiagonal, kv * (1.0 - e)),
            (
                C1Bound::DetW1,
                4.0 * kp * kv * m * (e - 1.0).powi(2)
                    / (kv * kv * (e + 1.0).powi(2) + 4.0 * kp * m * (1.0 - e)),
            ),
        ];
        let (active, upper) = min_by_value(&bounds);
        if upper > 0.0 {
            Ok(C1Interval {
                upper,
                active,
                bounds,
            })
        } else {
            Err(C1Empty::NonPositiveUpperBound {
                bound: active,
                value: upper,
            })
        }
    }

    /// (E.6), (E.10): det W2 = −A c2² + B c2 − C with its discriminant and roots.
    pub fn det_w2_quadratic(&self, variant: W2Variant) -> DetW2Quadratic {
        let (a, b, c) = self.w2_coefficients(variant).quadratic();
        let discriminant = b * b - 4.0 * a * c;
        let roots = (discriminant > 0.0).then(|| {
            let s = discriminant.sqrt();
            ((b - s) / (2.0 * a), (b + s) / (2.0 * a))
        });
        DetW2Quadratic {
            a,
            b,
            c,
            discriminant,
            roots,
        }
    }

    /// (6.9), (6.10), (E.3), (E.4), (E.5), (E.10): the c2 interval where M21, M22 and W2 are positive
    /// definite (App. E puts (E.3), (E.5) and (E.10) together), for the chosen statement of W2.
    pub fn c2_interval(&self, variant: W2Variant) -> Result<C2Interval, C2Empty> {
        let k = self.w2_coefficients(variant);
        let quadratic = self.det_w2_quadratic(variant);
        let Some((minus, plus)) = quadratic.roots else {
            return Err(C2Empty::DiscriminantNonPositive {
                discriminant: quadratic.discriminant,
            });
        };
        if quadratic.b <= 0.0 {
            return Err(C2Empty::RootsNotPositive { b: quadratic.b });
        }
        let (kr, jmin, jmax, psi) = (
            self.gains.kr,
            self.plant.j_min,
            self.plant.j_max,
            self.params.psi,
        );
        let (upper_active, upper) = min_by_value(&[
            (C2Bound::SqrtJminKr, (jmin * kr).sqrt()),
            (C2Bound::SqrtM22, (jmax * kr * 2.0 / (2.0 - psi)).sqrt()),
            (C2Bound::AngularDiagonal, k.kw / k.d),
            (C2Bound::RootPlus, plus),
        ]);
        let (lower_active, lower) = max_by_value(&[
            (C2Bound::AttitudeDiagonal, k.b / k.a),
            (C2Bound::RootMinus, minus),
        ]);
        if lower < upper {
            Ok(C2Interval {
                lower,
                lower_active,
                upper,
                upper_active,
                quadratic,
            })
        } else {
            Err(C2Empty::BoundsCross {
                lower,
                lower_active,
                upper,
                upper_active,
            })
        }
    }

    /// (6.11) at (c1, c2), with the weight κ of V = V1 + κ V2 (κ = 1 is the thesis).
    pub fn final_condition_weighted(
        &self,
        c1: f64,
        c2: f64,
        variant: W2Variant,
        kappa: f64,
    ) -> FinalCondition {
        let l1 = lambda_min2(&self.w1(c1));
        let l2 = kappa * lambda_min2(&self.w2(c2, variant));
        let n = operator_norm2(&self.w_tilde_weighted(c1, c2, kappa));
        let margin = 4.0 * l1 * l2 - n * n;
        let lambda_min_q = lambda_min2(&Matrix2::new(l1, -n / 2.0, -n / 2.0, l2));
        FinalCondition {
            lambda_min_w1: l1,
            lambda_min_w2: l2,
            w_tilde_norm: n,
            margin,
            lambda_min_q,
            holds: l1 > 0.0 && l2 > 0.0 && margin > 0.0,
        }
    }

    /// (6.11) at (c1, c2).
    pub fn final_condition(&self, c1: f64, c2: f64, variant: W2Variant) -> FinalCondition {
        self.final_condition_weighted(c1, c2, variant, 1.0)
    }

    /// The block matrix M of Sec. 8.2 (i), with the weight κ (κ = 1 is the thesis).
    pub fn block_matrix_weighted(
        &self,
        c1: f64,
        c2: f64,
        variant: W2Variant,
        kappa: f64,
    ) -> Matrix4<f64> {
        let w1 = self.w1(c1);
        let w2 = self.w2(c2, variant) * kappa;
        let half = self.w_tilde_weighted(c1, c2, kappa) * -0.5;
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<2, 2>(0, 0).copy_from(&w1);
        m.fixed_view_mut::<2, 2>(0, 2).copy_from(&half);
        m.fixed_view_mut::<2, 2>(2, 0).copy_from(&half.transpose());
        m.fixed_view_mut::<2, 2>(2, 2).copy_from(&w2);
        m
    }

    /// Sec. 8.2 (i) at (c1, c2).
    pub fn block_criterion(&self, c1: f64, c2: f64, variant: W2Variant) -> BlockCriterion {
        let lambda_min = lambda_min4(&self.block_matrix_weighted(c1, c2, variant, 1.0));
        BlockCriterion {
            lambda_min,
            holds: lambda_min > 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::thesis_analysis;

    #[test]
    fn the_weighted_block_matrix_weights_w2_by_kappa() {
        // M_κ = [[W1, −½W̃_κ], [−½W̃_κᵀ, κW2]] (Sec. 8.2 (i)), for κ ≠ 1 where κ and 1/κ differ.
        let an = thesis_analysis();
        let (c1, c2) = (0.7, 0.05);
        for kappa in [0.1, 3.0] {
            for v in [W2Variant::Printed, W2Variant::Rederived] {
                let m = an.block_matrix_weighted(c1, c2, v, kappa);
                let w2 = an.w2(c2, v) * kappa;
                let half = an.w_tilde_weighted(c1, c2, kappa) * -0.5;
                let w1 = an.w1(c1);
                for i in 0..2 {
                    for j in 0..2 {
                        assert_eq!(m[(i, j)], w1[(i, j)]);
                        assert_eq!(m[(2 + i, 2 + j)], w2[(i, j)], "κ = {kappa}");
                        assert_eq!(m[(i, 2 + j)], half[(i, j)]);
                        assert_eq!(m[(2 + j, i)], half[(i, j)]);
                    }
                }
            }
        }
    }

    fn pd_by_trace_det(m: &Matrix2<f64>) -> bool {
        m.trace() > 0.0 && m.determinant() > 0.0
    }

    #[test]
    fn c1_interval_is_exactly_where_m11_m12_w1_are_pd() {
        let an = thesis_analysis();
        let iv = an.c1_interval().unwrap();
        for f in [0.2, 0.5, 0.9, 0.999] {
            let c1 = iv.upper * f;
            assert!(
                pd_by_trace_det(&an.m11(c1))
                    && pd_by_trace_det(&an.m12(c1))
                    && pd_by_trace_det(&an.w1(c1))
            );
        }
        // Just past the bound the active matrix loses definiteness (negative control of (6.8)).
        let c1 = iv.upper * 1.001;
        assert!(!(pd_by_trace_det(&an.m11(c1)) && pd_by_trace_det(&an.w1(c1))));
    }

    /// Each of the three bounds of (6.8), active or not, is where its own matrix loses definiteness:
    /// det M11 = 0, W1's velocity diagonal = 0, det W1 = 0 — over random masses, gains and ψ, so a wrong
    /// inactive bound (which never moves c1^max) is caught too. The det W1 bound is always the active one:
    /// it is below k_v(1 − e) (its ratio to it is 4k_pm(1 − e)/(k_v²(1 + e)² + 4k_pm(1 − e)) < 1) and, by
    /// AM–GM on its denominator, at most √(mk_p)(1 − e)^{3/2}/(1 + e) < √(mk_p): the first two bounds of
    /// (6.8) are implied by the third.
    #[test]
    fn every_c1_bound_is_the_root_of_its_own_condition() {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(61);
        for _ in 0..300 {
            let an = random_analysis(&mut rng);
            let Ok(iv) = an.c1_interval() else { continue };
            let rel = |residual: f64, scale: f64| residual.abs() <= 1e-9 * scale;
            for (which, c1) in iv.bounds {
                let ok = match which {
                    C1Bound::SqrtMassKp => {
                        rel(an.m11(c1).determinant(), an.plant.mass * an.gains.kp)
                    }
                    C1Bound::VelocityDiagonal => rel(an.w1(c1)[(1, 1)], an.gains.kv),
                    C1Bound::DetW1 => {
                        let w = an.w1(c1);
                        rel(
                            w.determinant(),
                            (w[(0, 0)] * w[(1, 1)]).abs() + w[(0, 1)].powi(2),
                        )
                    }
                };
                assert!(
                    ok,
                    "{which:?} = {c1} is not the root of its condition ({an:?})"
                );
            }
            let smallest = iv.bounds.iter().map(|b| b.1).fold(f64::INFINITY, f64::min);
            assert_eq!(iv.upper, smallest);
            assert_eq!(iv.active, C1Bound::DetW1);
        }
    }

    #[test]
    fn c2_interval_is_exactly_where_m21_w2_are_pd() {
        let an = thesis_analysis();
        for v in W2Variant::ALL {
            let Ok(iv) = an.c2_interval(v) else { continue };
            let inside = |c2: f64| pd_by_trace_det(&an.m21(c2)) && pd_by_trace_det(&an.w2(c2, v));
            for f in [0.01, 0.5, 0.99] {
                assert!(inside(iv.lower + f * iv.width()), "{v:?}");
            }
            assert!(!inside(iv.lower - 1e-3 * iv.width()), "{v:?}");
            assert!(!inside(iv.upper + 1e-3 * iv.width()), "{v:?}");
        }
    }

    fn random_analysis(rng: &mut rand_chacha::ChaCha8Rng) -> Analysis {
        use rand::Rng;
        let mut an = thesis_analysis();
        let mut log_uniform = |lo: f64, hi: f64| 10f64.powf(rng.random_range(lo..hi));
        an.plant.mass = log_uniform(-1.0, 1.0);
        an.plant.j_min = log_uniform(-3.0, -1.0);
        an.plant.j_max = an.plant.j_min * log_uniform(0.0, 1.0);
        an.plant.gamma = log_uniform(-2.0, 1.0);
        an.gains.kp = log_uniform(-2.0, 2.0);
        an.gains.kv = log_uniform(-2.0, 2.0);
        an.gains.kr = log_uniform(-2.0, 2.0);
        an.gains.kw = log_uniform(-2.0, 2.0);
        an.params.psi = log_uniform(-3.0, -0.05);
        an.params.omega_max = log_uniform(-3.0, 0.0);
        an
    }

    /// Over random plants, gains and parameters, every variant's c2 interval is exactly where M21, M22
    /// (E.3)–(E.4) and W2 (E.5) are all positive definite: inside just within each end, outside just
    /// beyond it — so no bound of (6.9)–(6.10), active or not, may be too small.
    #[test]
    fn c2_interval_is_where_m21_m22_w2_are_pd_over_random_analyses() {
        use rand::SeedableRng;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(69);
        let mut nonempty = 0;
        for _ in 0..400 {
            let an = random_analysis(&mut rng);
            for v in W2Variant::ALL {
                let Ok(iv) = an.c2_interval(v) else { continue };
                nonempty += 1;
                let inside = |c2: f64| {
                    pd_by_trace_det(&an.m21(c2))
                        && pd_by_trace_det(&an.m22(c2))
                        && pd_by_trace_det(&an.w2(c2, v))
                };
                let h = 1e-6 * iv.width();
                assert!(
                    inside(iv.lower + h) && inside(iv.upper - h),
                    "{v:?} {iv:?} {an:?}"
                );
                assert!(
                    !inside(iv.lower - h) && !inside(iv.upper + h),
                    "{v:?} {iv:?} {an:?}"
                );
            }
        }
        assert!(
            nonempty > 50,
            "the sweep must reach non-empty intervals ({nonempty})"
        );
    }

    /// (6.11) `holds` is exactly λ_min(W1) > 0 ∧ λ_min(W2) > 0 ∧ 4λ_min(W1)λ_min(W2) > ‖W̃‖², recomputed by
    /// nalgebra's eigen- and singular values, at random analyses with (c1, c2) near their intervals.
    /// No analysis at which (6.11) holds is known (`examples/search_6_11.rs`: none in 2·10⁶ trials), so
    /// this pins the margin and the failing side only.
    #[test]
    fn final_condition_agrees_with_its_definition() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(611);
        let mut checked = 0;
        for _ in 0..2000 {
            let an = random_analysis(&mut rng);
            let v = W2Variant::Rederived;
            let (Ok(i1), Ok(i2)) = (an.c1_interval(), an.c2_interval(v)) else {
                continue;
            };
            let c1 = i1.upper * rng.random_range(0.0..1.2);
            let c2 = i2.lower + i2.width() * rng.random_range(-0.2..1.2);
            let kappa = 10f64.powf(rng.random_range(-4.0..6.0));
            let fc = an.final_condition_weighted(c1, c2, v, kappa);
            let l1 = an.w1(c1).symmetric_eigenvalues().min();
            let l2 = kappa * an.w2(c2, v).symmetric_eigenvalues().min();
            let n = an.w_tilde_weighted(c1, c2, kappa).singular_values().max();
            let scale = 1e-9 * (n * n + (4.0 * l1 * l2).abs());
            assert!((fc.lambda_min_w1 - l1).abs() <= 1e-9 * l1.abs().max(1e-12));
            assert!((fc.lambda_min_w2 - l2).abs() <= 1e-9 * l2.abs().max(1e-12));
            assert!((fc.w_tilde_norm - n).abs() <= 1e-9 * n);
            assert!((fc.margin - (4.0 * l1 * l2 - n * n)).abs() <= scale);
            assert_eq!(fc.holds, l1 > 0.0 && l2 > 0.0 && 4.0 * l1 * l2 > n * n);
            checked += 1;
        }
        assert!(checked > 200, "{checked}");
    }

    #[test]
    fn empty_c2_interval_reports_reason() {
        // Huge k_v drives b/a past every upper bound.
        let mut an = thesis_analysis();
        an.gains.kv = 200.0;
        assert!(matches!(
            an.c2_interval(W2Variant::Printed),
            Err(C2Empty::BoundsCross { .. }
                | C2Empty::DiscriminantNonPositive { .. }
                | C2Empty::RootsNotPositive { .. })
        ));
        // ψ → 1: e_R^max → 1, the c1 bounds vanish.
        let mut an = thesis_analysis();
        an.params.psi = 1.0;
        assert!(matches!(
            an.c1_interval(),
            Err(C1Empty::NonPositiveUpperBound { .. })
        ));
    }

    #[test]
    fn final_condition_equals_pd_of_sec65_matrix_and_implies_block() {
        let an = thesis_analysis();
        // A synthetic check on a scaled problem: compare margin sign with λ_min(Q) sign on a grid.
        for &(c1, c2) in &[(0.1, 0.2), (0.3, 0.19), (0.01, 0.21)] {
            for v in W2Variant::ALL {
                let f = an.final_condition(c1, c2, v);
                assert_eq!(f.holds, f.lambda_min_q > 0.0);
                if f.holds {
                    assert!(an.block_criterion(c1, c2, v).holds);
                }
            }
        }
    }

    #[test]
    fn block_criterion_flags_indefinite_and_accepts_definite() {
        // Independent: for a decoupled problem (W̃ = 0 impossible here) compare λ_min(M) with the
        // Schur complement test W1 ≻ 0 ∧ W2 − ¼ W̃ᵀ W1⁻¹ W̃ ≻ 0.
        let an = thesis_analysis();
        let v = W2Variant::Printed;
        for &(c1, c2) in &[(0.05, 0.2), (0.3, 0.2), (0.2, 0.185)] {
            let w1 = an.w1(c1);
            let wt = an.w_tilde(c1, c2);
            let schur = an.w2(c2, v) - wt.transpose() * w1.try_inverse().unwrap() * wt * 0.25;
            let expect = pd_by_trace_det(&w1) && pd_by_trace_det(&schur);
            assert_eq!(an.block_criterion(c1, c2, v).holds, expect);
        }
    }
}
