//! The certificate file (JSON): everything a checker needs to re-verify the result from the file alone.
//!
//! Every real number is a decimal string that parses (Rust `str::parse::<f64>`, IEEE round-to-nearest)
//! to exactly the f64 the certifier used: the shortest round-trip representation. The content hash is
//! FNV-1a 64 over the canonical JSON of the certificate with `content_hash` empty — it detects edits,
//! it is not a signature.

use serde::{Deserialize, Serialize};

use super::region::{Leaf, RegionOptions};

/// The certificate format tag. /2 added the leaf verdict `decreasing_second_order`; /3 adds
/// `equilibrium_box` (the LES claim is at the exact equilibrium in it, not at the f64 point x = 0).
pub const FORMAT: &str = "hoverproof-certificate/3";

/// The tags the checker reads. /1 and /2 are not among them: their LES claim was proved at the f64
/// point x = 0, which is an equilibrium only up to rounding (re-certify to get a /3 file).
pub const FORMATS_READ: &[&str] = &[FORMAT];

/// A decimal string of an f64 that parses back to exactly it.
pub fn exact(x: f64) -> String {
    format!("{x:?}")
}

/// The certificate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Certificate {
    /// [`FORMAT`].
    pub format: String,
    /// The hoverproof version that wrote it.
    pub tool_version: String,
    /// The coordinates and the chart, in words.
    pub coordinates: String,
    /// The claim, in words.
    pub claim: String,
    /// The platform, as the TOML `Platform::from_toml` reads.
    pub platform_toml: String,
    /// k_p, k_v, k_R, k_ω.
    pub gains: [String; 4],
    /// The constant reference: p_r and r̂1.
    pub reference_position: [String; 3],
    /// r̂1.
    pub reference_heading: [String; 3],
    /// R_eq = R_d at rest (row-major), the chart's base point.
    pub equilibrium_attitude: [[String; 3]; 3],
    /// X* (chart coordinates, inf and sup per coordinate): the box in which the exact equilibrium x*
    /// of the closed loop exists and is unique (Krawczyk: K(X*) ⊂ int X*); the LES claim is over X*.
    pub equilibrium_box: EquilibriumBoxFile,
    /// L, lower triangular with positive diagonal (row-major); V(x) = xᵀ L Lᵀ x = ‖Lᵀx‖².
    pub lyapunov_factor: Vec<Vec<String>>,
    /// P = L Lᵀ rounded to f64 (information only: the certified matrix is L Lᵀ exactly).
    pub p_rounded: Vec<Vec<String>>,
    /// Q of AᵀP + PA = −Q (how L was found; not needed to check).
    pub q_diagonal: Vec<String>,
    /// How P was chosen, in words (information).
    #[serde(default)]
    pub p_choice: String,
    /// μ_LES: N + Nᵀ ≼ −μ I for the whitened Jacobian at hover (as proved by the certifier).
    pub les_margin: String,
    /// λ in V̇ ≤ −λV.
    pub lambda: String,
    /// The level c.
    pub c: String,
    /// ρ: the claim holds on ρ² ≤ V ≤ c.
    pub inner_radius: String,
    /// R ≥ √c: the root cube [−R, R]¹² of the partition (y coordinates).
    pub root_half_width: String,
    /// The pieces of the segment [0, y] of the mean-value form.
    pub t_splits: Vec<String>,
    /// The leaves of the dyadic partition of the root cube.
    pub boxes: Vec<Leaf>,
    /// The options of the search (information).
    pub search: RegionOptions,
    /// FNV-1a 64 of the canonical JSON with this field empty, hex.
    pub content_hash: String,
}

/// The box X* = [lower, upper] (12 decimal strings each).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EquilibriumBoxFile {
    /// inf of each coordinate.
    pub lower: Vec<String>,
    /// sup of each coordinate.
    pub upper: Vec<String>,
}

/// FNV-1a, 64 bit.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for b in bytes {
        h ^= *b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

impl Certificate {
    /// The hash of the content (with `content_hash` blanked).
    pub fn compute_hash(&self) -> String {
        let mut c = self.clone();
        c.content_hash = String::new();
        let text = serde_json::to_string(&c).expect("serialisable");
        format!("{:016x}", fnv1a(text.as_bytes()))
    }

    /// Sets `content_hash`.
    pub fn seal(mut self) -> Self {
        self.content_hash = self.compute_hash();
        self
    }

    /// Pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("serialisable")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `exact` is what the module doc promises the checker: a decimal string that parses back to
    /// exactly the f64 (bit for bit, the sign of zero and subnormals included), and the shortest
    /// such ("0.1", not "0.1000000000000000055511151231257827").
    #[test]
    fn exact_strings_parse_back_to_the_same_f64() {
        let xs = [
            0.0,
            -0.0,
            0.1,
            1.0 / 3.0,
            -2.5e-300,
            f64::MIN_POSITIVE / 8.0,
            1e300,
            f64::MAX,
            123456.789,
        ];
        for x in xs {
            let s = exact(x);
            let back: f64 = s.parse().unwrap_or_else(|e| panic!("{x:e} → {s:?}: {e}"));
            assert_eq!(back.to_bits(), x.to_bits(), "{x:e} → {s:?}");
        }
        assert_eq!(exact(0.1), "0.1");
        assert_eq!(exact(-0.0), "-0.0");
    }
}
