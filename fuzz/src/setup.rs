//! What one falsification campaign is about: the platform and gains (the controller), the
//! analysis parameters ψ, δ, ω^max, e_p^max of Ch. 6, the multipliers c1, c2 of (6.16)–(6.17),
//! and the speed bound v_max that 𝒟 (6.12) itself does not impose.

use bounds::conditions::{C1Interval, C2Interval};
use bounds::{Analysis, AnalysisParams, PlantConstants, W2Variant};
use model::{Allocation, Gains, HoverController, HoverDirection, Platform, Reference};
use nalgebra::{Matrix3, SymmetricEigen};
use num_dual::Dual64;
use serde::{Deserialize, Serialize};

use crate::error::FuzzError;

/// 𝒟 leaves ‖v‖ free; the samplers draw ‖v‖ < v_max with this default [m/s]. On the thesis
/// platform k_v v_max ≈ 0.84 mg, so ‖f_r‖ can fall to ≈ 16 % of mg (where the App. D premise
/// ‖f_r‖ ≥ mg matters: at 5 m/s no bound broke) but never vanish (f_r = 0 needs ‖v‖ ≥ mg/k_v ≈ 14.3
/// m/s, where R_d (5.5) is undefined).
pub const DEFAULT_V_MAX: f64 = 12.0;

/// Where each analysis parameter came from, for the report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamsProvenance {
    /// "bounds::AnalysisParams::thesis_reproduction (Sec 7.2 reproduced; e_p^max assumed)" or "user".
    pub source: String,
    /// Parameters whose value the thesis does not state and which were assumed.
    pub assumed: Vec<String>,
}

/// The campaign's fixed data, in f64 and in dual numbers.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The thesis law (5.4)–(5.17), no saturation.
    pub controller: HoverController<f64>,
    /// The same controller in dual numbers, for exact derivatives along the flow.
    pub controller_dual: HoverController<Dual64>,
    /// The reference: hover at the origin with heading r̂1 = e1 (so e_p = p).
    pub reference: Reference<f64>,
    /// Plant constants, gains and parameters as the bounds crate sees them.
    pub analysis: Analysis,
    /// c1 of (6.16).
    pub c1: f64,
    /// c2 of (6.17).
    pub c2: f64,
    /// The c1 interval (6.8) c1 was chosen from.
    pub c1_upper: f64,
    /// The c2 interval (6.9)–(6.10) for the printed W2 (6.41), c2's source.
    pub c2_interval: (f64, f64),
    /// Whether c2 is also inside the interval of the re-derived W2 (see [`W2Variant::Rederived`]).
    pub c2_admissible_rederived: bool,
    /// Sampler bound on ‖v‖ (not part of 𝒟).
    pub v_max: f64,
    /// Where ψ, δ, ω^max, e_p^max came from.
    pub provenance: ParamsProvenance,
    /// Name of the platform, for the report.
    pub platform_name: String,
}

/// The serialisable description of a setup, printed in every report.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SetupSummary {
    pub platform: String,
    pub gains: Gains,
    pub params: AnalysisParams,
    pub provenance: ParamsProvenance,
    pub gravity: f64,
    pub gamma: f64,
    pub c1: f64,
    pub c2: f64,
    pub c1_interval: (f64, f64),
    pub c2_interval_printed_w2: (f64, f64),
    pub c2_admissible_rederived_w2: bool,
    pub v_max: f64,
}

impl Setup {
    /// The thesis platform (Table 7.1), gains (7.6), and the Sec. 7.2 parameters the bounds
    /// crate reproduces (e_p^max = 1 m and g = 9.81 assumed), c1, c2 at their interval midpoints.
    pub fn thesis() -> Result<Self, FuzzError> {
        let mut provenance = ParamsProvenance {
            source: "bounds::AnalysisParams::thesis_reproduction (psi, delta, omega_max solved from the printed c1^max and c2 interval of Sec 7.2)".into(),
            assumed: vec!["ep_max = 1 m (unstated)".into(), "g = 9.81 m/s^2 (unstated)".into()],
        };
        provenance
            .assumed
            .push("c1, c2 = midpoints of (6.8) and (6.9)-(6.10) with printed W2 (6.41)".into());
        let mut s = Self::new(
            &Platform::thesis_quadrotor(),
            &Gains::THESIS,
            AnalysisParams::thesis_reproduction(),
            DEFAULT_V_MAX,
            provenance,
        )?;
        s.platform_name = "thesis quadrotor (Table 7.1)".into();
        Ok(s)
    }

    /// A setup for any hoverable platform; c1, c2 are the midpoints of their admissible intervals.
    pub fn new(
        platform: &Platform,
        gains: &Gains,
        params: AnalysisParams,
        v_max: f64,
        provenance: ParamsProvenance,
    ) -> Result<Self, FuzzError> {
        params.validate()?;
        gains.validate()?;
        if !(v_max.is_finite() && v_max > 0.0) {
            return Err(FuzzError::invalid("v_max", "must be finite and > 0", v_max));
        }
        let alloc = Allocation::new(platform);
        let hover = HoverDirection::default_for(&alloc).ok_or(FuzzError::OutsideClass(
            "no b in ker F2 with F1 b != 0 (not hoverable, Sec 5.1)".into(),
        ))?;
        let gamma = bounds::gamma(&alloc.f1, &alloc.f2).ok_or(FuzzError::OutsideClass(
            "rank F2 < 3: gamma (6.26) does not exist".into(),
        ))?;
        let [j_min, _, j_max] = sorted_eigenvalues(&platform.inertia);
        let plant = PlantConstants::new(platform.mass, platform.gravity, j_min, j_max, gamma)?;
        let analysis = Analysis::new(plant, *gains, params);
        let c1_iv: C1Interval = analysis
            .c1_interval()
            .map_err(|e| FuzzError::NoMultiplier(format!("c1 (6.8): {e:?}")))?;
        let c2_iv: C2Interval = analysis
            .c2_interval(W2Variant::Printed)
            .map_err(|e| FuzzError::NoMultiplier(format!("c2 (6.9)-(6.10): {e:?}")))?;
        let c1 = 0.5 * c1_iv.upper;
        let c2 = 0.5 * (c2_iv.lower + c2_iv.upper);
        let c2_admissible_rederived = analysis
            .c2_interval(W2Variant::Rederived)
            .map(|iv| iv.lower < c2 && c2 < iv.upper)
            .unwrap_or(false);
        let controller = HoverController::new(platform, &alloc, &hover, gains);
        Ok(Setup {
            controller_dual: controller.cast(),
            controller,
            reference: Reference::hover_at(nalgebra::Vector3::zeros()),
            analysis,
            c1,
            c2,
            c1_upper: c1_iv.upper,
            c2_interval: (c2_iv.lower, c2_iv.upper),
            c2_admissible_rederived,
            v_max,
            provenance,
            platform_name: "user platform".into(),
        })
    }

    /// The same setup with other analysis parameters (validated; c1, c2 re-chosen).
    pub fn with_params(&self, params: AnalysisParams, v_max: f64) -> Result<Self, FuzzError> {
        let mut provenance = self.provenance.clone();
        if params != self.analysis.params {
            provenance.source = "user".into();
            provenance.assumed.retain(|a| !a.starts_with("ep_max"));
        }
        let mut out = Self::from_controller(
            &self.controller,
            self.analysis.plant,
            params,
            v_max,
            provenance,
        )?;
        out.platform_name = self.platform_name.clone();
        Ok(out)
    }

    fn from_controller(
        controller: &HoverController<f64>,
        plant: PlantConstants,
        params: AnalysisParams,
        v_max: f64,
        provenance: ParamsProvenance,
    ) -> Result<Self, FuzzError> {
        params.validate()?;
        if !(v_max.is_finite() && v_max > 0.0) {
            return Err(FuzzError::invalid("v_max", "must be finite and > 0", v_max));
        }
        let g = controller.gains;
        let gains = Gains::new(g.kp, g.kv, g.kr, g.kw)?;
        let analysis = Analysis::new(plant, gains, params);
        let c1_iv = analysis
            .c1_interval()
            .map_err(|e| FuzzError::NoMultiplier(format!("c1 (6.8): {e:?}")))?;
        let c2_iv = analysis
            .c2_interval(W2Variant::Printed)
            .map_err(|e| FuzzError::NoMultiplier(format!("c2 (6.9)-(6.10): {e:?}")))?;
        let c2 = 0.5 * (c2_iv.lower + c2_iv.upper);
        Ok(Setup {
            controller: *controller,
            controller_dual: controller.cast(),
            reference: Reference::hover_at(nalgebra::Vector3::zeros()),
            analysis,
            c1: 0.5 * c1_iv.upper,
            c2,
            c1_upper: c1_iv.upper,
            c2_interval: (c2_iv.lower, c2_iv.upper),
            c2_admissible_rederived: analysis
                .c2_interval(W2Variant::Rederived)
                .map(|iv| iv.lower < c2 && c2 < iv.upper)
                .unwrap_or(false),
            v_max,
            provenance,
            platform_name: String::new(),
        })
    }

    /// Overrides c1, c2 (e.g. with tuned values from the bounds crate).
    pub fn with_multipliers(mut self, c1: f64, c2: f64) -> Self {
        self.c1 = c1;
        self.c2 = c2;
        self
    }

    /// e_R^max = √(ψ(2 − ψ)) of (6.53).
    pub fn attitude_error_max(&self) -> f64 {
        self.analysis.attitude_error_max()
    }

    /// θ_max = arccos(1 − ψ): the rotation angle of R_dᵀR at which Ψ = ψ (C.5).
    pub fn angle_max(&self) -> f64 {
        (1.0 - self.analysis.params.psi).acos()
    }

    /// mg.
    pub fn weight(&self) -> f64 {
        self.analysis.plant.weight()
    }

    /// 1 + δ/(1 − δ²) of (D.8).
    pub fn heading_factor(&self) -> f64 {
        let d = self.analysis.params.delta;
        1.0 + d / (1.0 - d * d)
    }

    /// The report header.
    pub fn summary(&self) -> SetupSummary {
        let g = self.controller.gains;
        SetupSummary {
            platform: self.platform_name.clone(),
            gains: Gains {
                kp: g.kp,
                kv: g.kv,
                kr: g.kr,
                kw: g.kw,
            },
            params: self.analysis.params,
            provenance: self.provenance.clone(),
            gravity: self.analysis.plant.gravity,
            gamma: self.analysis.plant.gamma,
            c1: self.c1,
            c2: self.c2,
            c1_interval: (0.0, self.c1_upper),
            c2_interval_printed_w2: self.c2_interval,
            c2_admissible_rederived_w2: self.c2_admissible_rederived,
            v_max: self.v_max,
        }
    }
}

fn sorted_eigenvalues(j: &Matrix3<f64>) -> [f64; 3] {
    let e = SymmetricEigen::new(*j).eigenvalues;
    let mut v = [e[0], e[1], e[2]];
    v.sort_by(f64::total_cmp);
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix2;

    /// Positive definite by Sylvester's criterion (independent of bounds' eigenvalue code).
    fn pd(m: &Matrix2<f64>) -> bool {
        m[(0, 0)] > 0.0 && m.determinant() > 0.0
    }

    /// (6.9)–(6.10), (6.17): re-choosing c1, c2 with the same parameters (`with_params`, the second
    /// constructor) gives the same multipliers as `Setup::new`: c2 the midpoint of the printed-W2
    /// interval, strictly inside it, and the re-derived-W2 flag true exactly when M21(c2) and the
    /// re-derived W2(c2) are positive definite.
    #[test]
    fn with_params_rechooses_c2_at_the_midpoint_of_its_interval() {
        let s = Setup::thesis().unwrap();
        let again = s.with_params(s.analysis.params, s.v_max).unwrap();
        let (lo, hi) = again.c2_interval;
        assert_eq!(again.c2, 0.5 * (lo + hi));
        assert!(lo < again.c2 && again.c2 < hi, "{lo} < {} < {hi}", again.c2);
        assert_eq!((again.c1, again.c2), (s.c1, s.c2));
        let a = &again.analysis;
        let rederived_pd = pd(&a.m21(again.c2)) && pd(&a.w2(again.c2, W2Variant::Rederived));
        assert_eq!(again.c2_admissible_rederived, rederived_pd);
        assert_eq!(again.c2_admissible_rederived, s.c2_admissible_rederived);
    }

    /// Bad input to `with_params` gets an error naming the field: the sampler's v_max must be
    /// finite and > 0 (0, a negative value, ∞ and NaN are rejected; a small positive one is not).
    #[test]
    fn with_params_rejects_a_v_max_that_is_not_finite_and_positive() {
        let s = Setup::thesis().unwrap();
        for bad in [0.0, -1.0, f64::INFINITY, f64::NAN] {
            let e = s.with_params(s.analysis.params, bad).unwrap_err();
            assert!(e.to_string().starts_with("invalid v_max:"), "{bad}: {e}");
        }
        assert!(s.with_params(s.analysis.params, 1e-3).is_ok());
    }

    /// (D.8): the heading factor is 1 + δ/(1 − δ²), here in the form (1 + δ − δ²)/((1 − δ)(1 + δ)),
    /// at the thesis δ and at δ/2 (setups re-chosen by `with_params`), and 1 at δ = 0.
    #[test]
    fn d8_heading_factor_is_one_plus_delta_over_one_minus_delta_squared() {
        let s = Setup::thesis().unwrap();
        let d0 = s.analysis.params.delta;
        assert!(d0 > 0.0);
        for delta in [0.0, 0.5 * d0, d0] {
            let params = AnalysisParams {
                delta,
                ..s.analysis.params
            };
            let hf = s.with_params(params, s.v_max).unwrap().heading_factor();
            let want = (1.0 + delta - delta * delta) / ((1.0 - delta) * (1.0 + delta));
            assert!((hf - want).abs() < 1e-14, "delta {delta}: {hf} vs {want}");
        }
    }
}
