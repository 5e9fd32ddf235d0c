//! Platform fixtures (the star, common-tilt and general-tilt hexarotors) and the Sec. 1.2 claim,
//! citing [27], that a tilted star hexarotor stays hoverable after any single rotor failure.

use super::*;

// ---------------------------------------------------------------------------------------------
// Sec 1.2: the tilted star hexarotor after a rotor failure ([27])
// ---------------------------------------------------------------------------------------------

/// A hexarotor in the thesis parametrisation (2.3)–(2.4): l = 0.4 m, tilt α (alternating α_i), φ,
/// c_f = 0.01, c⁺_τ = 0.002, k_i = (−1)^(i−1), 12 N per rotor, m = 2.5 kg.
pub fn star_hexarotor(alpha_deg: f64, phi_deg: f64) -> Platform {
    let layout = Layout {
        n: 6,
        arm_length: 0.4,
        phi_deg,
        alpha_deg,
        beta_deg: 0.0,
        thrust_coefficient: 0.01,
        drag_coefficient: 0.002,
        directions: None,
        thrust_min: 0.0,
        thrust_max: 12.0,
    };
    let name = if phi_deg == 0.0 {
        format!("star hexarotor (2.3)–(2.4), α = {alpha_deg}°")
    } else {
        format!("hexarotor (2.3)–(2.4), φ = {phi_deg}°, α = {alpha_deg}°")
    };
    Platform::from_layout(
        name,
        2.5,
        Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.055)),
        9.81,
        &layout,
    )
    .expect("valid hexarotor")
}

/// A star hexarotor whose every arm is tilted by the same angle about its own arm axis (explicit rotors,
/// outside (2.4)'s alternating pattern), with spin directions `k`.
pub fn common_tilt_hexarotor(alpha_deg: f64, k: [i8; 6]) -> Platform {
    let mut p = star_hexarotor(0.0, 0.0);
    for (i, r) in p.rotors.iter_mut().enumerate() {
        let th = i as f64 * std::f64::consts::PI / 3.0;
        let axis = model::so3::rot_z(th) * model::so3::rot_x(alpha_deg.to_radians()) * Vector3::z();
        r.axis = axis.into();
        r.direction = k[i];
    }
    p.name = format!("star hexarotor, common tilt {alpha_deg}° about every arm, k = {k:?}");
    p
}

/// One design's single-failure record: (failures survived (Prop 4.2 hoverable), failures keeping (4.3),
/// worst margin, hoverable with all rotors).
pub(super) type FailureRecord = (usize, usize, f64, bool);

/// The [`FailureRecord`] of one design.
pub(super) fn failure_record(p: &Platform) -> FailureRecord {
    let opts = HoverOptions::default();
    let rows = failure_table(p, 1, &opts).unwrap_or_default();
    let survived = rows
        .iter()
        .filter(|r| r.analysis.hover.statically_hoverable)
        .count();
    let positive = rows
        .iter()
        .filter(|r| positive_kernel_holds(&r.analysis.allocation.f2))
        .count();
    let worst = rows
        .iter()
        .map(|r| {
            r.analysis
                .hover
                .solution
                .as_ref()
                .map_or(f64::NEG_INFINITY, |s| s.margin)
        })
        .fold(f64::INFINITY, f64::min);
    (
        survived,
        positive,
        worst,
        Analysis::of(p).hover.statically_hoverable,
    )
}

/// A star hexarotor (arms at 60° steps, l = 0.4 m, the [`star_hexarotor`] coefficients) in the
/// general model (2.15)–(2.17): rotor i's axis is tilted by `tilt[i].0` degrees about its arm
/// (sideways) and `tilt[i].1` degrees about the tangent (inward/outward), spin directions `k`.
pub fn general_tilt_hexarotor(tilt: [(f64, f64); 6], k: [i8; 6]) -> Platform {
    let mut p = star_hexarotor(0.0, 0.0);
    for (i, r) in p.rotors.iter_mut().enumerate() {
        let th = i as f64 * std::f64::consts::PI / 3.0;
        let axis = model::so3::rot_z(th)
            * model::so3::rot_x(tilt[i].0.to_radians())
            * model::so3::rot_y(tilt[i].1.to_radians())
            * Vector3::z();
        r.axis = axis.into();
        r.direction = k[i];
    }
    p.name = format!("star hexarotor, per-rotor tilts {tilt:?} (deg), k = {k:?}");
    p
}

/// The ordered search of the general model for a failure-tolerant star hexarotor: for each spin
/// pattern, tilt about the arm or the tangent, and tilt size, every sign pattern of the six tilts.
pub(super) fn witness_search() -> (Option<(Platform, FailureRecord)>, usize) {
    let spins: [[i8; 6]; 2] = [[1, -1, 1, -1, 1, -1], [1, 1, -1, -1, 1, -1]];
    let mut tried = 0;
    for k in spins {
        // Inward/outward (about the tangent) before sideways tilts, the middle size first: the
        // order only decides how soon a witness is met, and every design tried is counted.
        for about_tangent in [true, false] {
            for alpha in [20.0, 10.0, 30.0] {
                for signs in 0u32..64 {
                    let mut tilt = [(0.0, 0.0); 6];
                    for (i, t) in tilt.iter_mut().enumerate() {
                        let a = if signs >> i & 1 == 1 { -alpha } else { alpha };
                        *t = if about_tangent { (0.0, a) } else { (a, 0.0) };
                    }
                    let p = general_tilt_hexarotor(tilt, k);
                    tried += 1;
                    let rec = failure_record(&p);
                    if rec.0 == 6 && rec.2 > 0.0 && rec.3 {
                        return (Some((p, rec)), tried);
                    }
                }
            }
        }
    }
    (None, tried)
}

/// Sec 1.2 hexarotor-failure-robust: ([27]) "a conventional star-shaped hexarotor can be made tolerant to a single rotor
/// failure" — an existential claim (verdict rule 2): a witness verifies it, only a proof of
/// impossibility could violate it, and a failed search is `not_checked` with what was tried.
/// The witness is searched in the general model (2.15)–(2.17) (per-rotor tilts on a star) and
/// checked with the static-hover LP (Prop 4.2, `HoverOptions::default()` margin) after each of the
/// six single failures; the cited families (the thesis parametrisation (2.4), a common tilt) are
/// kept in the evidence.
pub fn sec_1_2_hexarotor_failure_robust(ctx: &AuditContext) -> Outcome {
    let cited = cited_families(ctx);
    let (found, tried) = witness_search();
    let searched = "star arms (l = 0.4 m, 60° apart), 12 N per rotor, m = 2.5 kg; spins PNPNPN and PPNNPN; every sign pattern of a tilt of 10°, 20° or 30° about the arm or about the tangent";
    let evidence = json!({ "cited_families": cited.evidence, "cited_families_verdict": cited.verdict.as_str(), "witness_search": { "space": searched, "designs_tried": tried } });
    match found {
        Some((p, (survived, positive, worst, _))) => {
            let mut evidence = evidence;
            evidence["witness"] = json!({ "platform": p.name, "rotors": platform_json(&p), "single_failures_survived": survived, "single_failures_keeping_4_3": positive, "worst_margin_after_a_failure": worst });
            Outcome::verified(
                format!(
                    "witness in the general model (2.15)–(2.17): {} stays statically hoverable (LP with margin, Prop 4.2) after each of the 6 single failures, worst margin {worst:.3} (design {tried} of the search); the thesis parametrisation (2.4) itself cannot represent it",
                    p.name
                ),
                evidence,
            )
        }
        None => Outcome::not_checked(format!(
            "existential claim, no witness found and no impossibility proof: {tried} designs tried ({searched}); the cited families: {}",
            cited.summary
        )),
    }
}

/// Sec. 1.2 ([27]): "applying a modest, common tilt to all the spinning axes, a conventional star-shaped
/// hexarotor can be made tolerant to a single rotor failure (static hover after a fault)".
///
/// Evaluated on three readings: (A) the thesis's own parametrisation (2.3)–(2.4) (α_i alternating, k_i
/// alternating), (B) the same with φ = 60° (the Y shape, not a star; a control), (C) explicit rotors with
/// every arm tilted by the same +α about its arm axis, for both alternating and PPNNPN spins.
pub(super) fn cited_families(ctx: &AuditContext) -> Outcome {
    let _ = ctx;
    let tilts = [5.0, 10.0, 20.0, 30.0];
    let mut designs: Vec<(String, &'static str, Platform)> = Vec::new();
    for a in tilts {
        designs.push((format!("A α={a}"), "A", star_hexarotor(a, 0.0)));
    }
    designs.push(("B φ=60 α=20".into(), "B", star_hexarotor(20.0, 60.0)));
    for a in tilts {
        designs.push((
            format!("C α={a} k=PNPNPN"),
            "C",
            common_tilt_hexarotor(a, [1, -1, 1, -1, 1, -1]),
        ));
        designs.push((
            format!("C α={a} k=PPNNPN"),
            "C",
            common_tilt_hexarotor(a, [1, 1, -1, -1, 1, -1]),
        ));
    }
    let mut table = Vec::new();
    let (mut a_robust, mut a_all_lose_4_3, mut b_robust, mut c_robust) =
        (false, true, false, Vec::new());
    for (label, reading, p) in &designs {
        let (survived, positive, worst, nominal) = failure_record(p);
        let robust = survived == 6;
        match *reading {
            "A" => {
                a_robust |= robust;
                a_all_lose_4_3 &= positive == 0;
            }
            "B" => b_robust = robust,
            _ => {
                if robust {
                    c_robust.push(label.clone());
                }
            }
        }
        table.push(json!({ "design": label, "hoverable_with_all_rotors": nominal, "single_failures_survived": survived, "single_failures_keeping_4_3": positive, "worst_margin_after_a_failure": worst }));
    }
    let evidence = json!({ "designs": table, "common_parameters": "l = 0.4 m, c_f = 0.01, c⁺_τ = 0.002, 12 N per rotor, m = 2.5 kg, g = 9.81, ℋ margin fraction 10 %", "why_A_fails": "with α_i and k_i both alternating each moment column is the untilted PNPNPN column scaled row-wise by the same factors, so ker F2 does not depend on α: the tilt cannot help" });
    if a_robust {
        return Outcome::verified(
            "within the thesis parametrisation (2.3)–(2.4) the tilted star hexarotor survives every single failure",
            evidence,
        );
    }
    if !c_robust.is_empty() {
        return Outcome::inconsistent(
            format!(
                "the claim holds for a common tilt of every arm ({}) but not for the thesis's own parametrisation (2.4) with alternating α_i, under which every single failure loses (4.3); the Y hexarotor survives every failure: {b_robust}",
                c_robust.join(", ")
            ),
            evidence,
        );
    }
    Outcome::violated(
        format!(
            "no tilted star hexarotor tried survives every single failure: with (2.3)–(2.4) (alternating α_i, k_i) every failure {} (4.3), and a common tilt of every arm about its axis (α = 5–30°, PNPNPN or PPNNPN) fails too; only the Y hexarotor (φ = 60°, not star-shaped) survives every failure ({b_robust}). [27]'s design cannot be represented by the thesis's model as stated, or the claim does not hold in it",
            if a_all_lose_4_3 {
                "loses"
            } else {
                "mostly loses"
            }
        ),
        evidence.clone(),
        json!({ "platform": "star hexarotor (2.3)–(2.4), α = 20°, rotor 1 failed", "rotors": platform_json(&star_hexarotor(20.0, 0.0).without_rotors(&[1]).expect("valid")), "positive_kernel_t_star": positive_kernel(&Allocation::new(&star_hexarotor(20.0, 0.0).without_rotors(&[1]).expect("valid")).f2).map(|x| x.0) }),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::judge::Verdict;

    fn ctx() -> AuditContext {
        AuditContext::thesis_default().with_budget(120)
    }

    #[test]
    fn hexarotor_failure_finding() {
        let o = sec_1_2_hexarotor_failure_robust(&ctx());
        println!("{}\n{:#}", o.summary, o.evidence["witness"]);
        // Verdict rule 2: an existential claim is never violated by a failed search.
        assert_ne!(o.verdict, Verdict::Violated);
        // Negative control: the cited families alone find no witness (their search fails), and that
        // failure is what used to be reported as `violated`.
        let cited = cited_families(&ctx());
        assert_ne!(cited.verdict, Verdict::Verified);
        let rows = cited.evidence["designs"].as_array().unwrap();
        let a20 = rows.iter().find(|r| r["design"] == "A α=20").unwrap();
        assert_eq!(
            a20["single_failures_keeping_4_3"], 0,
            "every single failure loses (4.3)"
        );
        let y = rows.iter().find(|r| r["design"] == "B φ=60 α=20").unwrap();
        assert_eq!(
            y["single_failures_survived"], 6,
            "the Y hexarotor survives every single failure"
        );
    }
}
