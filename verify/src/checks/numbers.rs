//! Numbers the thesis prints about its own simulations: Table 7.1, the noise of Sec. 7.2, the
//! initial condition of Sec. 7.3.3.

use nalgebra::{Matrix3, Rotation3, Vector3};
use serde_json::json;

use super::attitude::psi;
use super::sample::mat_json;
use crate::judge::{AuditContext, Outcome};

/// Table 7.1 as printed, and the numbers Sec. 7.2's text gives for the same platform.
mod printed {
    pub const MASS_TABLE: f64 = 3.0;
    pub const MASS_TEXT: f64 = 3.0;
    pub const INERTIA_DIAG: [f64; 3] = [0.050, 0.052, 0.080];
    pub const ARM_LENGTH: f64 = 0.525;
    pub const DIAMETER_TEXT: f64 = 1.05;
    pub const MAX_THRUST_PER_ROTOR: f64 = 15.0;
    pub const THRUST_COEFFICIENT: f64 = 0.01;
}

/// Table 7.1: the table agrees with the text of Sec. 7.2 (mass, diameter = 2 l) and with the
/// platform under audit (mass, inertia).
pub fn table_7_1(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let j = ctx.platform.inertia;
    let diag_ok = (0..3).all(|i| (j[(i, i)] - printed::INERTIA_DIAG[i]).abs() < 1e-12)
        && (0..3).all(|i| (0..3).all(|k| i == k || j[(i, k)] == 0.0));
    let checks = [
        (
            "table mass = text mass",
            (printed::MASS_TABLE - printed::MASS_TEXT).abs() < 1e-12,
        ),
        (
            "2 l = platform diameter of the text",
            (2.0 * printed::ARM_LENGTH - printed::DIAMETER_TEXT).abs() < 1e-12,
        ),
        (
            "platform mass = table",
            (ctx.platform.mass - printed::MASS_TABLE).abs() < 1e-12,
        ),
        ("platform inertia = table", diag_ok),
    ];
    let failed: Vec<&str> = checks
        .iter()
        .filter(|(_, ok)| !ok)
        .map(|(n, _)| *n)
        .collect();
    let evidence = json!({
        "checks": checks.iter().map(|(n, ok)| json!({ "check": n, "holds": ok })).collect::<Vec<_>>(),
        "max_input_per_rotor": printed::MAX_THRUST_PER_ROTOR / printed::THRUST_COEFFICIENT,
    });
    if failed.is_empty() {
        Outcome::verified(
            "Table 7.1 agrees with the text (m = 3 kg, diameter 1.05 m = 2 l) and with the audited platform",
            evidence,
        )
    } else {
        Outcome::inconsistent(
            format!("Table 7.1 disagrees: {}", failed.join(", ")),
            evidence,
        )
    }
}

/// Sec 7.2 noise-std-0.89: an Ornstein–Uhlenbeck process with decay s = 0.1, amplitude 0.2 and frequency factor 2
/// "produces a standard deviation at steady state of 0.89".
///
/// The thesis does not say how amplitude and frequency factor combine; with the diffusion
/// σ = amplitude × factor, dx = −s x dt + σ dW has stationary std σ / sqrt(2 s).
pub fn sec_7_2_noise_std_0_89(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let (s, amplitude, factor, printed) = (0.1f64, 0.2f64, 2.0f64, 0.89f64);
    let sigma = amplitude * factor;
    let std = sigma / (2.0 * s).sqrt();
    // The exact discretisation at the 2 ms sampling gives the same stationary std.
    let dt = 0.002f64;
    let a = (-s * dt).exp();
    let q = sigma * sigma * (1.0 - (-2.0 * s * dt).exp()) / (2.0 * s);
    let discrete_std = (q / (1.0 - a * a)).sqrt();
    let evidence = json!({
        "assumed": "diffusion σ = amplitude × frequency factor = 0.4 (the thesis does not state the combination)",
        "stationary_std": std, "discrete_stationary_std_dt_0.002": discrete_std, "printed": printed,
    });
    if (std - printed).abs() <= 0.005 {
        Outcome::unstated(
            format!(
                "consistent only under an assumed reading: σ = 0.2 × 2 gives σ/sqrt(2s) = {std:.4} ≈ 0.89; the combination rule is not stated"
            ),
            evidence,
        )
    } else {
        Outcome::violated(
            format!("σ/sqrt(2s) = {std:.4} ≠ 0.89 under the reading σ = amplitude × factor"),
            evidence.clone(),
            evidence,
        )
    }
}

/// Sec 7.3.3 R0-89deg: the printed R(0) is a rotation of 89° about x_B.
pub fn sec_7_3_3_r0_89deg(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let printed = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.01745, -0.99985, 0.0, 0.99985, 0.01745);
    let exact = Rotation3::from_axis_angle(&Vector3::x_axis(), 89f64.to_radians()).into_inner();
    let err = (printed - exact).abs().max();
    let evidence = json!({ "printed": mat_json(&printed), "rotation_89deg_about_x": mat_json(&exact), "max_entry_difference": err, "printed_half_ulp": 0.5e-5 });
    if err <= 0.5e-5 {
        Outcome::verified(
            format!("printed R(0) = R_X(89°) to its 5 decimals (max entry difference {err:.1e})"),
            evidence,
        )
    } else {
        Outcome::inconsistent(
            format!("printed R(0) differs from R_X(89°) by {err:.1e}"),
            evidence,
        )
    }
}

/// Sec. 7.3.3: "an initial attitude error function value of approximately 0.985".
///
/// At t = 0, e_p = p(0) − p_r = 0 and v = 0, so f_r = mg e3 (5.4); with d⋆ = e3 (7.5) and heading
/// R_r e1 = e1, (5.5)–(5.6) give R_d(0) = I and Ψ(0) = 1 − cos 89° = 0.98255 from the text's own R(0).
pub fn psi0(ctx: &AuditContext) -> Outcome {
    if let Some(o) = ctx.require_thesis_platform() {
        return o;
    }
    let r0 = Rotation3::from_axis_angle(&Vector3::x_axis(), 89f64.to_radians()).into_inner();
    let rd0 = Matrix3::identity();
    let p = psi(&r0, &rd0);
    let printed = 0.985;
    let evidence = json!({
        "Psi_from_R0_89deg": p, "printed": printed, "R_d0": "I (f_r(0) = mg e3, d⋆ = e3, R_r e1 = e1 through (5.4)–(5.6))",
        "note": "model-backed R_d(0) pending: needs model::controller::desired_rotation",
        "readings": { "R(0) = R_X(89°)": p, "text": "Ψ(0) ≈ 0.985" },
    });
    if (p - printed).abs() <= 0.0005 {
        Outcome::verified(format!("Ψ(R(0), R_d(0)) = {p:.5} ≈ 0.985"), evidence)
    } else {
        Outcome::inconsistent(
            format!(
                "the text's R(0) (89° about x_B) gives Ψ(0) = 1 − cos 89° = {p:.5}, which rounds to 0.983, not the stated ≈ 0.985"
            ),
            evidence,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    /// The exact discretisation of the OU process at 2 ms has the continuous stationary std:
    /// q/(1 − a²) = σ²/(2s) exactly, so the two evidence numbers agree to rounding.
    #[test]
    fn sec_7_2_noise_discretisation_keeps_the_stationary_std() {
        let o = sec_7_2_noise_std_0_89(&AuditContext::thesis_default());
        let e = &o.evidence;
        let (std, discrete) = (
            e["stationary_std"].as_f64().unwrap(),
            e["discrete_stationary_std_dt_0.002"].as_f64().unwrap(),
        );
        assert!((std - 0.4 / 0.2f64.sqrt()).abs() < 1e-15, "{std}");
        assert!((std - discrete).abs() <= 1e-9 * std, "{std} vs {discrete}");
    }

    /// Off the thesis platform, or on one that is not Table 7.1 (the verdicts on the thesis platform
    /// are pinned by tests/reviewed_verdicts.tsv and the audit snapshots).
    #[test]
    fn other_platforms() {
        let c = AuditContext::thesis_default();
        let mut other = c.clone();
        other.thesis_platform = false;
        assert_eq!(psi0(&other).verdict, Verdict::NotChecked);
        other.thesis_platform = true;
        other.platform.mass = 2.0;
        assert_eq!(
            table_7_1(&other).verdict,
            Verdict::Inconsistent,
            "a platform that is not Table 7.1 is flagged"
        );
    }
}
