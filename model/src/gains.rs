//! Controller gains (5.4), (5.10), isotropic per Remark 3: K_Δ = k_Δ I₃.

use serde::{Deserialize, Serialize};

use crate::error::ModelError;

/// The four scalar gains of the hover controller (Remark 3: K_Δ = k_Δ I₃).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    /// Position gain k_p of (5.4).
    pub kp: f64,
    /// Velocity gain k_v of (5.4).
    pub kv: f64,
    /// Attitude gain k_R of (5.10).
    pub kr: f64,
    /// Angular-velocity gain k_ω of (5.10).
    pub kw: f64,
}

/// The range every gain must lie in (issue 18).
pub const GAIN_RANGE: (f64, f64) = (1e-9, 1e9);

impl Gains {
    /// The gains chosen in (7.6): k_p = 0.55, k_v = 2.06, k_R = 8.16, k_ω = 0.7.
    pub const THESIS: Gains = Gains {
        kp: 0.55,
        kv: 2.06,
        kr: 8.16,
        kw: 0.7,
    };

    /// Validated gains: every gain finite and > 0.
    pub fn new(kp: f64, kv: f64, kr: f64, kw: f64) -> Result<Self, ModelError> {
        let g = Gains { kp, kv, kr, kw };
        g.validate()?;
        Ok(g)
    }

    /// Checks that every gain is finite and strictly positive.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (name, v) in [
            ("kp", self.kp),
            ("kv", self.kv),
            ("kr", self.kr),
            ("kw", self.kw),
        ] {
            if !v.is_finite() || v <= 0.0 {
                return Err(ModelError::invalid(
                    format!("gains.{name}"),
                    "must be finite and > 0",
                    v,
                ));
            }
            // The scales the analysis and the simulator support (docs/robustness.md): beyond them the
            // Lyapunov matrices and the control force overflow.
            let (lo, hi) = GAIN_RANGE;
            if !(lo..=hi).contains(&v) {
                return Err(ModelError::invalid(
                    format!("gains.{name}"),
                    format!(
                        "must be in [{lo:e}, {hi:e}] (the scales the model's numerics support)"
                    ),
                    v,
                ));
            }
        }
        Ok(())
    }

    /// Parses `kp,kv,kR,kw` (the CLI form).
    pub fn parse_csv(s: &str) -> Result<Self, ModelError> {
        let parts: Vec<&str> = s.split(',').map(str::trim).collect();
        if parts.len() != 4 {
            return Err(ModelError::Parse {
                field: "gains".into(),
                message: format!("expected four comma-separated numbers kp,kv,kR,kw, got {s:?}"),
            });
        }
        let mut v = [0.0; 4];
        for (i, (p, name)) in parts.iter().zip(["kp", "kv", "kr", "kw"]).enumerate() {
            v[i] = p.parse::<f64>().map_err(|_| ModelError::Parse {
                field: format!("gains.{name}"),
                message: format!("{p:?} is not a number"),
            })?;
        }
        Gains::new(v[0], v[1], v[2], v[3])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A gain that is not finite and > 0 is refused under that rule, naming the gain: ≤ 0, NaN and
    /// ±∞ each (the supported-scale rule comes only after it).
    #[test]
    fn a_gain_not_finite_and_positive_is_refused_by_that_rule() {
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let g = Gains {
                kv: bad,
                ..Gains::THESIS
            };
            let e = g.validate().unwrap_err().to_string();
            assert!(
                e.contains("gains.kv") && e.contains("must be finite and > 0"),
                "{bad}: {e}"
            );
        }
        assert!(Gains::THESIS.validate().is_ok());
    }
}
