//! The plant constants the Lyapunov analysis uses: m, g, λ_min(J), λ_max(J) and γ of (6.26).
//! Nothing else of the platform enters Ch. 6.

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use crate::error::{BoundsError, positive};

/// Plant constants of Ch. 6.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantConstants {
    /// Mass m [kg].
    pub mass: f64,
    /// Gravity g [m/s²] (not stated in the thesis; 9.81 is the usual assumption).
    pub gravity: f64,
    /// λ_min(J) [kg m²].
    pub j_min: f64,
    /// λ_max(J) [kg m²].
    pub j_max: f64,
    /// (6.26): γ = σ_max(F1)/σ_min(F2).
    pub gamma: f64,
}

impl PlantConstants {
    /// Validated constants: all finite and > 0, and λ_min(J) ≤ λ_max(J).
    pub fn new(
        mass: f64,
        gravity: f64,
        j_min: f64,
        j_max: f64,
        gamma: f64,
    ) -> Result<Self, BoundsError> {
        positive("plant.mass", mass)?;
        positive("plant.gravity", gravity)?;
        positive("plant.j_min", j_min)?;
        positive("plant.j_max", j_max)?;
        positive("plant.gamma", gamma)?;
        if j_min > j_max {
            return Err(BoundsError::invalid(
                "plant.j_min",
                "must be <= plant.j_max",
                j_min,
            ));
        }
        Ok(PlantConstants {
            mass,
            gravity,
            j_min,
            j_max,
            gamma,
        })
    }

    /// The constants of a model platform: m, g, the extreme eigenvalues of J, and γ from its F1, F2.
    /// `Err` names `plant.gamma` when rank F2 < 3 (γ does not exist: the platform is outside Sec. 5.1).
    pub fn from_platform(platform: &model::Platform) -> Result<Self, BoundsError> {
        let alloc = model::Allocation::new(platform);
        let [j_min, _, j_max] = platform.inertia_eigenvalues();
        let gamma = gamma(&alloc.f1, &alloc.f2).ok_or_else(|| {
            BoundsError::invalid("plant.gamma", "needs rank F2 = 3 (sigma_min(F2) > 0)", 0.0)
        })?;
        PlantConstants::new(platform.mass, platform.gravity, j_min, j_max, gamma)
    }

    /// mg, the hover thrust that recurs in (6.30), (6.41), (D.11).
    pub fn weight(&self) -> f64 {
        self.mass * self.gravity
    }
}

/// (6.26): γ := σ_max(F1)/σ_min(F2), the bound on ‖P⊥ R F1 F2†‖. `None` when F2 is rank
/// deficient (σ_min(F2) = 0 among its min(rows, cols) singular values): the bound does not exist.
pub fn gamma(f1: &DMatrix<f64>, f2: &DMatrix<f64>) -> Option<f64> {
    // A 3 × n F2 with n < 3 has only n singular values, none of them the missing third one.
    if f2.nrows() != 3 || f2.ncols() < 3 {
        return None;
    }
    let s1 = f1.clone().svd(false, false).singular_values;
    let s2 = f2.clone().svd(false, false).singular_values;
    let smax = s1.max();
    let smin = s2.min();
    (smin > 1e-12 * s2.max().max(f64::MIN_POSITIVE)).then(|| smax / smin)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thesis_platform_constants() {
        let c = PlantConstants::from_platform(&model::Platform::thesis_quadrotor()).unwrap();
        assert!((c.gamma - 3.522839753).abs() < 1e-8, "{}", c.gamma);
        assert_eq!((c.j_min, c.j_max), (0.05, 0.08));
        let collinear_failed = model::Platform::thesis_quadrotor()
            .without_rotors(&[1, 2])
            .unwrap();
        assert!(PlantConstants::from_platform(&collinear_failed).is_err());
    }

    #[test]
    fn rejects_nonpositive_and_swapped_inertia() {
        assert!(PlantConstants::new(3.0, 9.81, 0.05, 0.08, 1.0).is_ok());
        let e = PlantConstants::new(-3.0, 9.81, 0.05, 0.08, 1.0).unwrap_err();
        assert!(e.to_string().contains("plant.mass"));
        assert!(PlantConstants::new(3.0, f64::NAN, 0.05, 0.08, 1.0).is_err());
        let e = PlantConstants::new(3.0, 9.81, 0.09, 0.08, 1.0).unwrap_err();
        assert!(e.to_string().contains("j_min"));
    }

    #[test]
    fn gamma_of_diagonal_matrices_is_ratio_of_extreme_entries() {
        let f1 =
            DMatrix::from_row_slice(3, 4, &[2.0, 0., 0., 0., 0., 5.0, 0., 0., 0., 0., 1.0, 0.]);
        let f2 =
            DMatrix::from_row_slice(3, 4, &[4.0, 0., 0., 0., 0., 0.5, 0., 0., 0., 0., 3.0, 0.]);
        assert!((gamma(&f1, &f2).unwrap() - 5.0 / 0.5).abs() < 1e-12);
        let f2_rank2 =
            DMatrix::from_row_slice(3, 4, &[4.0, 0., 0., 0., 0., 0., 0., 0., 0., 0., 3.0, 0.]);
        assert_eq!(gamma(&f1, &f2_rank2), None);
    }
}
