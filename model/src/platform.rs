//! The platform: rotors (position, spin axis, coefficients, direction, limits), mass, inertia, gravity.
//!
//! Thesis Sec. 2.3 (2.3)–(2.7), Table 7.1. Three ways to build one: the thesis parametrisation
//! ([`Layout`], (2.3)–(2.4)), explicit per-rotor values ([`Rotor`]), and a TOML file ([`Platform::from_toml`]).
//! Every constructor validates once, here at the edge, with a [`ModelError`] naming the field and the rule.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::so3::{rot_x, rot_y, rot_z};

/// The most rotors the allocation-free hot path supports (matrices are padded to this width).
pub const MAX_ROTORS: usize = 12;

/// The scales the model's f64 numerics are built for (issue 18, docs/robustness.md). Outside them
/// the products the analysis forms (c_f l, m g, F Fᵀ, u = m g / c_f, ‖J ω‖²…) overflow, underflow to
/// zero or lose the rank decision, so a value outside is refused naming the field and the range.
/// They span insects to airships with orders of magnitude to spare.
pub mod scales {
    /// m \[kg\].
    pub const MASS: (f64, f64) = (1e-6, 1e6);
    /// g \[m/s²\].
    pub const GRAVITY: (f64, f64) = (1e-3, 1e3);
    /// The eigenvalues of J \[kg m²\].
    pub const INERTIA: (f64, f64) = (1e-12, 1e9);
    /// The arm length l \[m\] of the layout form.
    pub const ARM_LENGTH: (f64, f64) = (1e-6, 1e4);
    /// The largest |component| of a rotor position ᴮp_i \[m\] (0 allowed: a central rotor).
    pub const POSITION_MAX: f64 = 1e4;
    /// c_f \[N per unit of u = w²\].
    pub const THRUST_COEFFICIENT: (f64, f64) = (1e-12, 1e6);
    /// c⁺_τ \[N m per unit of u\].
    pub const DRAG_COEFFICIENT: (f64, f64) = (1e-15, 1e6);
    /// The largest |thrust limit| \[N\] (thrust_max may also be absent: unlimited).
    pub const THRUST_LIMIT_MAX: f64 = 1e9;
}

/// `field` must lie in `[lo, hi]`.
pub(crate) fn check_range(
    field: &str,
    v: f64,
    (lo, hi): (f64, f64),
    unit: &str,
) -> Result<(), ModelError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(ModelError::invalid(
            field,
            format!("must be in [{lo:e}, {hi:e}] {unit} (the scales the model's numerics support)"),
            v,
        ))
    }
}

/// One actuation unit: where it is, which way it thrusts, how strongly, and its limits.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotor {
    /// ᴮp_i, the propeller centre in the body frame \[m\] (2.3).
    pub position: [f64; 3],
    /// ᴮz_{P_i} = ᴮR_{P_i} e3, the spinning axis in the body frame (unit; normalised on validation).
    pub axis: [f64; 3],
    /// c_{f_i} > 0, thrust coefficient: thrust = c_f u_i with u_i = w_i² (2.6).
    pub thrust_coefficient: f64,
    /// c⁺_{τ_i} > 0, drag-moment coefficient (2.7).
    pub drag_coefficient: f64,
    /// k_i ∈ {−1, 1}: +1 counter-clockwise, −1 clockwise (2.5).
    pub direction: i8,
    /// Lowest thrust this rotor can give \[N\] (0 for a unidirectional propeller).
    #[serde(default)]
    pub thrust_min: f64,
    /// Highest thrust this rotor can give \[N\]; absent means unlimited (no saturation).
    #[serde(default = "unlimited")]
    pub thrust_max: f64,
}

fn unlimited() -> f64 {
    f64::INFINITY
}

impl Rotor {
    /// Spin axis as a vector.
    pub fn axis(&self) -> Vector3<f64> {
        Vector3::from(self.axis)
    }
    /// Position as a vector.
    pub fn position(&self) -> Vector3<f64> {
        Vector3::from(self.position)
    }
    /// The input bounds on u_i = w_i² implied by the thrust limits.
    pub fn input_limits(&self) -> (f64, f64) {
        (
            self.thrust_min / self.thrust_coefficient,
            self.thrust_max / self.thrust_coefficient,
        )
    }
}

/// (2.3), (2.4): the thesis parametrisation of a star- or Y-shaped platform.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Layout {
    /// Number of rotors n.
    pub n: usize,
    /// Arm length l \[m\].
    pub arm_length: f64,
    /// φ of (2.3) in degrees: 0 is the star shape, 60 the Y shape.
    #[serde(default)]
    pub phi_deg: f64,
    /// α of α_i = (−1)^(i−1) α, degrees.
    pub alpha_deg: f64,
    /// β of β_i = (−1)^(i−1) β, degrees.
    #[serde(default)]
    pub beta_deg: f64,
    /// c_f, the same for every rotor.
    pub thrust_coefficient: f64,
    /// c⁺_τ, the same for every rotor.
    pub drag_coefficient: f64,
    /// k_i; absent means alternating k_i = (−1)^(i−1), the choice that reproduces (7.3).
    #[serde(default)]
    pub directions: Option<Vec<i8>>,
    /// Lowest thrust per rotor \[N\].
    #[serde(default)]
    pub thrust_min: f64,
    /// Highest thrust per rotor \[N\]; absent means unlimited.
    #[serde(default = "unlimited")]
    pub thrust_max: f64,
}

impl Layout {
    /// (2.3): θ_i := (i − 1) 2π/n − ½(1 + (−1)^i) φ, for i = 1..n.
    pub fn theta(&self, i: usize) -> f64 {
        let sign = if i.is_multiple_of(2) { 1.0 } else { -1.0 }; // (−1)^i
        (i as f64 - 1.0) * 2.0 * std::f64::consts::PI / self.n as f64
            - 0.5 * (1.0 + sign) * self.phi_deg.to_radians()
    }

    /// (2.3), (2.4): the rotors, ᴮp_i = l R_Z(θ_i) e1, ᴮz_{P_i} = R_Z(θ_i) R_X(α_i) R_Y(β_i) e3.
    pub fn rotors(&self) -> Result<Vec<Rotor>, ModelError> {
        if let Some(d) = &self.directions
            && d.len() != self.n
        {
            return Err(ModelError::invalid(
                "layout.directions",
                format!("must list one direction per rotor (n = {})", self.n),
                d.len(),
            ));
        }
        Ok((1..=self.n)
            .map(|i| {
                let alternate = if i % 2 == 1 { 1.0 } else { -1.0 }; // (−1)^(i−1)
                let theta = self.theta(i);
                let alpha = alternate * self.alpha_deg.to_radians();
                let beta = alternate * self.beta_deg.to_radians();
                let position = rot_z(theta) * Vector3::x() * self.arm_length;
                let axis = rot_z(theta) * rot_x(alpha) * rot_y(beta) * Vector3::z();
                let direction = self
                    .directions
                    .as_ref()
                    .map_or(alternate as i8, |d| d[i - 1]);
                Rotor {
                    position: position.into(),
                    axis: axis.into(),
                    thrust_coefficient: self.thrust_coefficient,
                    drag_coefficient: self.drag_coefficient,
                    direction,
                    thrust_min: self.thrust_min,
                    thrust_max: self.thrust_max,
                }
            })
            .collect())
    }
}

/// A validated platform. Construct with [`Platform::new`], [`Platform::from_layout`],
/// [`Platform::from_toml`] or [`Platform::thesis_quadrotor`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Platform {
    /// A name for reports.
    pub name: String,
    /// m > 0 \[kg\].
    pub mass: f64,
    /// J, symmetric positive definite, in the body frame \[kg m²\].
    pub inertia: Matrix3<f64>,
    /// g > 0 \[m/s²\].
    pub gravity: f64,
    /// The rotors, 1 ≤ n ≤ [`MAX_ROTORS`].
    pub rotors: Vec<Rotor>,
}

/// The gravity the thesis uses without stating it (Sec. 7.2 gives no value; 9.81 m/s² is assumed).
pub const ASSUMED_GRAVITY: f64 = 9.81;

/// The on-disk form: exactly one of `layout` or `rotor` must be present.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct PlatformFile {
    name: Option<String>,
    mass: f64,
    inertia: [[f64; 3]; 3],
    gravity: Option<f64>,
    layout: Option<Layout>,
    rotor: Option<Vec<Rotor>>,
}

impl Platform {
    /// A platform from explicit rotors; validates everything (see the module docs for the rules).
    pub fn new(
        name: impl Into<String>,
        mass: f64,
        inertia: Matrix3<f64>,
        gravity: f64,
        rotors: Vec<Rotor>,
    ) -> Result<Self, ModelError> {
        let mut p = Platform {
            name: name.into(),
            mass,
            inertia,
            gravity,
            rotors,
        };
        p.validate()?;
        for r in &mut p.rotors {
            let a = Vector3::from(r.axis).normalize();
            r.axis = a.into();
            // `to_toml` writes "unlimited" as f64::MAX: read back, it is unlimited again (a finite
            // f64::MAX / c_f would otherwise become the input range that scales the hover margin).
            if r.thrust_max == f64::MAX {
                r.thrust_max = f64::INFINITY;
            }
        }
        Ok(p)
    }

    /// (2.3), (2.4): a platform from the thesis parametrisation.
    pub fn from_layout(
        name: impl Into<String>,
        mass: f64,
        inertia: Matrix3<f64>,
        gravity: f64,
        layout: &Layout,
    ) -> Result<Self, ModelError> {
        check_positive("layout.n", layout.n as f64)?;
        // Checked before the rotors are built: a huge n would otherwise allocate n rotors first.
        if layout.n > MAX_ROTORS {
            return Err(ModelError::invalid(
                "layout.n",
                format!("at most {MAX_ROTORS} rotors are supported"),
                layout.n,
            ));
        }
        check_range(
            "layout.arm_length",
            layout.arm_length,
            scales::ARM_LENGTH,
            "m",
        )?;
        check_range(
            "layout.thrust_coefficient",
            layout.thrust_coefficient,
            scales::THRUST_COEFFICIENT,
            "N",
        )?;
        check_range(
            "layout.drag_coefficient",
            layout.drag_coefficient,
            scales::DRAG_COEFFICIENT,
            "N m",
        )?;
        for (f, v) in [
            ("layout.phi_deg", layout.phi_deg),
            ("layout.alpha_deg", layout.alpha_deg),
            ("layout.beta_deg", layout.beta_deg),
        ] {
            check_finite(f, v)?;
        }
        Platform::new(name, mass, inertia, gravity, layout.rotors()?)
    }

    /// The tilted quadrotor of Sec. 7.2 / Table 7.1: n = 4, l = 0.525 m, φ = 0,
    /// α_i = (−1)^(i−1)·35°, β_i = (−1)^(i−1)·25°, c_f = 0.01, c⁺_τ = 0.002, m = 3 kg,
    /// J = diag(0.050, 0.052, 0.080), 15 N maximum thrust per rotor, g = 9.81 (assumed; unstated).
    ///
    /// Directions k_i = (−1)^(i−1) = (1, −1, 1, −1) reproduce the printed (7.3) to its 4 decimals
    /// (k_1 = +1 gives the first moment column (−0.0008, −0.0029, −0.0042); k_1 = −1 would not).
    pub fn thesis_quadrotor() -> Self {
        let layout = Layout {
            n: 4,
            arm_length: 0.525,
            phi_deg: 0.0,
            alpha_deg: 35.0,
            beta_deg: 25.0,
            thrust_coefficient: 0.01,
            drag_coefficient: 0.002,
            directions: None,
            thrust_min: 0.0,
            thrust_max: 15.0,
        };
        Platform::from_layout(
            "thesis tilted quadrotor (Table 7.1)",
            3.0,
            Matrix3::from_diagonal(&Vector3::new(0.050, 0.052, 0.080)),
            ASSUMED_GRAVITY,
            &layout,
        )
        .expect("the thesis platform is valid")
    }

    /// Reads a platform from TOML text. Unknown fields, missing fields, wrong types and every
    /// rule of [`Platform::new`] are errors naming the field.
    pub fn from_toml(text: &str) -> Result<Self, ModelError> {
        let file: PlatformFile = toml::from_str(text).map_err(|e| toml_error(text, &e))?;
        let inertia = Matrix3::from_row_slice(&file.inertia.concat());
        let gravity = file.gravity.unwrap_or(ASSUMED_GRAVITY);
        let name = file.name.unwrap_or_else(|| "platform".into());
        match (file.layout, file.rotor) {
            (Some(layout), None) => {
                Platform::from_layout(name, file.mass, inertia, gravity, &layout)
            }
            (None, Some(rotors)) => Platform::new(name, file.mass, inertia, gravity, rotors),
            (None, None) => Err(ModelError::Parse {
                field: "rotor".into(),
                message: "no rotors: give either a [layout] table or at least one [[rotor]]".into(),
            }),
            (Some(_), Some(_)) => Err(ModelError::Parse {
                field: "layout".into(),
                message: "give either [layout] or [[rotor]] entries, not both".into(),
            }),
        }
    }

    /// Reads a platform from a TOML file.
    pub fn from_file(path: &std::path::Path) -> Result<Self, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|e| ModelError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
        Platform::from_toml(&text)
    }

    /// Writes the platform as explicit-rotor TOML that [`Platform::from_toml`] reads back.
    pub fn to_toml(&self) -> String {
        #[derive(Serialize)]
        struct Out<'a> {
            name: &'a str,
            mass: f64,
            gravity: f64,
            inertia: [[f64; 3]; 3],
            rotor: Vec<Rotor>,
        }
        let j = &self.inertia;
        let rotor = self
            .rotors
            .iter()
            .map(|r| Rotor {
                thrust_max: if r.thrust_max.is_finite() {
                    r.thrust_max
                } else {
                    f64::MAX
                },
                ..r.clone()
            })
            .collect();
        let out = Out {
            name: &self.name,
            mass: self.mass,
            gravity: self.gravity,
            inertia: [
                [j[(0, 0)], j[(0, 1)], j[(0, 2)]],
                [j[(1, 0)], j[(1, 1)], j[(1, 2)]],
                [j[(2, 0)], j[(2, 1)], j[(2, 2)]],
            ],
            rotor,
        };
        toml::to_string(&out).expect("a validated platform serialises")
    }

    /// Number of rotors n.
    pub fn n(&self) -> usize {
        self.rotors.len()
    }

    /// The same platform with the listed rotors (1-based, as in the thesis) removed: a failed rotor
    /// stuck at zero contributes nothing to F, so the analysis is redone on the remaining ones.
    pub fn without_rotors(&self, failed: &[usize]) -> Result<Self, ModelError> {
        for &i in failed {
            if i == 0 || i > self.n() {
                return Err(ModelError::invalid(
                    "fail",
                    format!("rotor indices are 1..={}", self.n()),
                    i,
                ));
            }
        }
        let rotors: Vec<Rotor> = self
            .rotors
            .iter()
            .enumerate()
            .filter(|(i, _)| !failed.contains(&(i + 1)))
            .map(|(_, r)| r.clone())
            .collect();
        let mut name = self.name.clone();
        if !failed.is_empty() {
            name.push_str(&format!(" with rotor(s) {failed:?} failed"));
        }
        if rotors.is_empty() {
            return Err(ModelError::Parse {
                field: "fail".into(),
                message: "every rotor failed: nothing left to analyse".into(),
            });
        }
        Ok(Platform {
            name,
            rotors,
            ..self.clone()
        })
    }

    /// The eigenvalues of J in increasing order (λ_min(J), ·, λ_max(J)).
    pub fn inertia_eigenvalues(&self) -> [f64; 3] {
        let mut e: Vec<f64> = SymmetricEigen::new(self.inertia)
            .eigenvalues
            .iter()
            .copied()
            .collect();
        e.sort_by(|a, b| a.total_cmp(b));
        [e[0], e[1], e[2]]
    }

    fn validate(&self) -> Result<(), ModelError> {
        check_range("mass", self.mass, scales::MASS, "kg")?;
        check_range("gravity", self.gravity, scales::GRAVITY, "m/s²")?;
        // m g is then ≤ 1e9: finite, so no check of its own (one that could not fail was removed).
        validate_inertia(&self.inertia)?;
        if self.rotors.is_empty() {
            return Err(ModelError::invalid(
                "rotor",
                "at least one rotor is required",
                0,
            ));
        }
        if self.rotors.len() > MAX_ROTORS {
            return Err(ModelError::invalid(
                "rotor",
                format!("at most {MAX_ROTORS} rotors are supported"),
                self.rotors.len(),
            ));
        }
        for (i, r) in self.rotors.iter().enumerate() {
            let f = |name: &str| format!("rotor[{}].{name}", i + 1);
            for (k, v) in r.position.iter().enumerate() {
                let field = format!("{}[{k}]", f("position"));
                check_finite(&field, *v)?;
                let max = scales::POSITION_MAX;
                check_range(&field, v.abs(), (0.0, max), "m (absolute value)")?;
            }
            for (k, v) in r.axis.iter().enumerate() {
                check_finite(&format!("{}[{k}]", f("axis")), *v)?;
            }
            let axis_norm = Vector3::from(r.axis).norm();
            if axis_norm < 1e-9 {
                return Err(ModelError::invalid(
                    f("axis"),
                    "must be a nonzero vector",
                    r.axis,
                ));
            }
            // An overflowing norm would normalise the axis to zero without a word.
            if !axis_norm.is_finite() {
                return Err(ModelError::invalid(
                    f("axis"),
                    "must have a finite norm (components too large)",
                    r.axis,
                ));
            }
            check_range(
                &f("thrust_coefficient"),
                r.thrust_coefficient,
                scales::THRUST_COEFFICIENT,
                "N",
            )?;
            check_range(
                &f("drag_coefficient"),
                r.drag_coefficient,
                scales::DRAG_COEFFICIENT,
                "N m",
            )?;
            // ν_{2,i} (2.17) = (c_f S(p_i) − k_i c_τ I) ẑ_{P_i} must be finite for F to exist.
            let axis = Vector3::from(r.axis) / axis_norm;
            let moment = crate::allocation::moment_column(
                r.thrust_coefficient,
                r.drag_coefficient,
                f64::from(r.direction),
                &r.position(),
                &axis,
            );
            if !moment.iter().all(|x| x.is_finite()) {
                return Err(ModelError::invalid(
                    f("position"),
                    "gives a moment column c_f p × ẑ_P (2.17) that overflows",
                    r.position,
                ));
            }
            if r.direction != 1 && r.direction != -1 {
                return Err(ModelError::invalid(
                    f("direction"),
                    "must be 1 (CCW) or -1 (CW)",
                    r.direction,
                ));
            }
            check_finite(&f("thrust_min"), r.thrust_min)?;
            let limit = (0.0, scales::THRUST_LIMIT_MAX);
            check_range(
                &f("thrust_min"),
                r.thrust_min.abs(),
                limit,
                "N (absolute value)",
            )?;
            // f64::MAX is how `to_toml` writes "unlimited" (TOML has no portable infinity).
            if r.thrust_max.is_finite() && r.thrust_max < f64::MAX {
                check_range(
                    &f("thrust_max"),
                    r.thrust_max.abs(),
                    limit,
                    "N (absolute value; leave it out for unlimited)",
                )?;
            }
            if r.thrust_max.is_nan() {
                return Err(ModelError::invalid(
                    f("thrust_max"),
                    "must be a number",
                    r.thrust_max,
                ));
            }
            if r.thrust_min > r.thrust_max {
                return Err(ModelError::invalid(
                    f("thrust_min"),
                    format!("must not exceed thrust_max = {}", r.thrust_max),
                    r.thrust_min,
                ));
            }
            for (j, other) in self.rotors.iter().enumerate().take(i) {
                // Coaxial pairs (same position, e.g. the Y shape φ = π/3 of (2.3)) are real designs; a rotor
                // identical in position, axis and direction to another is a copy-paste duplicate.
                let same_axis = (r.axis().normalize() - other.axis().normalize()).norm() < 1e-9;
                if (r.position() - other.position()).norm() < 1e-9
                    && same_axis
                    && r.direction == other.direction
                {
                    return Err(ModelError::invalid(
                        f("position"),
                        format!(
                            "duplicates rotor[{}] (same position, axis and direction)",
                            j + 1
                        ),
                        r.position,
                    ));
                }
            }
        }
        Ok(())
    }
}

/// J must be finite, symmetric (to 1e-9 relative) and positive definite.
pub fn validate_inertia(j: &Matrix3<f64>) -> Result<(), ModelError> {
    if j.iter().any(|v| !v.is_finite()) {
        return Err(ModelError::invalid(
            "inertia",
            "every entry must be finite",
            j.as_slice(),
        ));
    }
    // Every entry of a positive definite J is at most λ_max in size: refused before the eigensolver,
    // which is slow to converge (or does not) on entries near the f64 limits.
    let (_, hi) = scales::INERTIA;
    if j.amax() > hi {
        return Err(ModelError::invalid(
            "inertia",
            format!(
                "entries must be at most {hi:e} kg m² in size (the scales the model's numerics support)"
            ),
            j.as_slice(),
        ));
    }
    let scale = j.norm().max(f64::MIN_POSITIVE);
    if (j - j.transpose()).norm() > 1e-9 * scale {
        return Err(ModelError::invalid(
            "inertia",
            "must be symmetric",
            j.as_slice(),
        ));
    }
    // On J / max|J_ij| (entries in [−1, 1]) with a bounded number of sweeps.
    let amax = j.amax().max(f64::MIN_POSITIVE);
    let Some(eig) =
        SymmetricEigen::try_new(*j / amax, f64::EPSILON, 10_000).map(|e| e.eigenvalues * amax)
    else {
        return Err(ModelError::invalid(
            "inertia",
            "its eigenvalues could not be computed",
            j.as_slice(),
        ));
    };
    if eig.iter().any(|&l| l <= 0.0) {
        return Err(ModelError::invalid(
            "inertia",
            "must be positive definite (eigenvalues > 0)",
            eig.as_slice(),
        ));
    }
    let (lo, hi) = scales::INERTIA;
    if eig.iter().any(|&l| !(lo..=hi).contains(&l)) {
        return Err(ModelError::invalid(
            "inertia",
            format!(
                "eigenvalues must be in [{lo:e}, {hi:e}] kg m² (the scales the model's numerics support)"
            ),
            eig.as_slice(),
        ));
    }
    // The dynamics (2.22) need J⁻¹; positive definite but tiny (det underflows) has none in f64.
    if !j
        .try_inverse()
        .is_some_and(|inv| inv.iter().all(|v| v.is_finite()))
    {
        return Err(ModelError::invalid(
            "inertia",
            "must have a finite inverse in f64 (entries too small)",
            j.as_slice(),
        ));
    }
    Ok(())
}

fn check_finite(field: &str, v: f64) -> Result<(), ModelError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ModelError::invalid(field, "must be finite", v))
    }
}

fn check_positive(field: &str, v: f64) -> Result<(), ModelError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(ModelError::invalid(field, "must be finite and > 0", v))
    }
}

/// Turns a TOML error into one naming the offending key: serde names it for unknown, missing and
/// duplicate fields; for a wrong type or value (where the backticks hold the value, not the key)
/// the key is read off the line the error points at, prefixed by its `[table]`; a syntax error with
/// no key names the byte offset.
pub(crate) fn toml_error(text: &str, e: &toml::de::Error) -> ModelError {
    let message = e.message().to_string();
    let named = ["unknown field", "missing field", "duplicate field"]
        .iter()
        .any(|p| message.starts_with(p));
    let field = named
        .then(|| message.split('`').nth(1).map(str::to_string))
        .flatten()
        .or_else(|| e.span().and_then(|s| key_at(text, s.start)))
        .unwrap_or_else(|| "toml".into());
    // The empty key `"" = …` is a key too: name it as TOML writes it.
    let field = if field.is_empty() {
        "\"\"".into()
    } else {
        field
    };
    let location = e
        .span()
        .map(|s| format!(" (at byte {})", s.start))
        .unwrap_or_default();
    ModelError::Parse {
        field,
        message: format!("{message}{location}"),
    }
}

/// The dotted key of the `key = value` line containing byte `at`, if there is one.
fn key_at(text: &str, at: usize) -> Option<String> {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = text[line_start..].lines().next().unwrap_or("");
    let (key, _) = line.split_once('=')?;
    let key = key.trim().trim_matches('"');
    let key_like = |k: &str| {
        k.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && k.chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'))
    };
    if !key_like(key) {
        return None;
    }
    let table = before[..line_start]
        .lines()
        .rev()
        .find_map(|l| l.trim().strip_prefix('[').and_then(|l| l.strip_suffix(']')))
        .map(|t| t.trim_matches(['[', ']']).trim().to_string());
    match table {
        // A header that is not a key (`[]`, `[{]`) names nothing: the byte offset will.
        Some(t) if !key_like(&t) => None,
        Some(t) => Some(format!("{t}.{key}")),
        None => Some(key.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Found by the 10⁶-case deep run: an empty `[]` header gave the field ".a".
    #[test]
    fn a_header_that_is_not_a_key_names_the_byte_instead() {
        let e = Platform::from_toml("[]\na=0=").unwrap_err();
        assert_eq!(e.field(), "toml", "{e}");
        assert!(e.to_string().contains("at byte"), "{e}");
        // And the empty key is named as written.
        let e = Platform::from_toml("\"\"=0").unwrap_err();
        assert_eq!(e.field(), "\"\"", "{e}");
    }

    const GOOD: &str = r#"
name = "quad"
mass = 3.0
inertia = [[0.05, 0, 0], [0, 0.052, 0], [0, 0, 0.08]]
[layout]
n = 4
arm_length = 0.525
alpha_deg = 35.0
beta_deg = 25.0
thrust_coefficient = 0.01
drag_coefficient = 0.002
thrust_max = 15.0
"#;

    fn err(text: &str) -> ModelError {
        Platform::from_toml(text).expect_err("must be rejected")
    }

    /// An absent thrust_max means unlimited, in a layout and in explicit rotors alike; the input
    /// limits are the thrust limits over c_f (u = w², thrust = c_f u).
    #[test]
    fn an_absent_thrust_max_is_unlimited_and_limits_scale_by_c_f() {
        let layout = Platform::from_toml(&GOOD.replace("thrust_max = 15.0\n", "")).unwrap();
        assert!(layout.rotors.iter().all(|r| r.thrust_max == f64::INFINITY));
        let explicit: String = Platform::thesis_quadrotor()
            .to_toml()
            .lines()
            .filter(|l| !l.starts_with("thrust_max"))
            .map(|l| format!("{l}\n"))
            .collect();
        let p = Platform::from_toml(&explicit).unwrap();
        assert!(p.rotors.iter().all(|r| r.thrust_max == f64::INFINITY));
        let mut r = p.rotors[0].clone();
        (r.thrust_min, r.thrust_max, r.thrust_coefficient) = (1.0, 6.0, 0.3);
        let (lo, hi) = r.input_limits();
        assert!(
            (lo - 1.0 / 0.3).abs() < 1e-12 && (hi - 20.0).abs() < 1e-12,
            "{lo}, {hi}"
        );
    }

    /// `to_toml` writes an unlimited rotor portably (f64::MAX, not `inf`, which not every TOML reader
    /// takes), and reads it back unlimited.
    #[test]
    fn an_unlimited_rotor_round_trips_without_inf() {
        let mut p = Platform::thesis_quadrotor();
        p.rotors[1].thrust_max = f64::INFINITY;
        let text = p.to_toml();
        assert!(!text.contains("inf"), "{text}");
        let back = Platform::from_toml(&text).unwrap();
        assert_eq!(back.rotors[1].thrust_max, f64::INFINITY);
        assert_eq!(back.rotors[0].thrust_max, p.rotors[0].thrust_max);
    }

    /// An inertia entry beyond the supported scale is refused by its own rule (before the eigensolver).
    #[test]
    fn an_inertia_beyond_the_supported_scale_names_the_scale_rule() {
        let (_, hi) = scales::INERTIA;
        let j = Matrix3::from_diagonal(&Vector3::new(2.0 * hi, 2.0 * hi, 2.0 * hi));
        let e = validate_inertia(&j).unwrap_err();
        assert_eq!(e.field(), "inertia");
        assert!(e.to_string().contains("at most"), "{e}");
        validate_inertia(&Matrix3::from_diagonal(&Vector3::new(0.05, 0.05, 0.08))).unwrap();
        // "At most": the bound itself is supported (the eigenvalue range [lo, hi] is closed too).
        validate_inertia(&(Matrix3::identity() * hi)).unwrap();
    }

    #[test]
    fn toml_layout_reproduces_the_thesis_platform() {
        let p = Platform::from_toml(GOOD).unwrap();
        let t = Platform::thesis_quadrotor();
        assert_eq!(p.rotors, t.rotors);
        assert_eq!(p.gravity, ASSUMED_GRAVITY);
    }

    #[test]
    fn explicit_toml_round_trips() {
        let t = Platform::thesis_quadrotor();
        let back = Platform::from_toml(&t.to_toml()).unwrap();
        assert_eq!(back.rotors, t.rotors);
        assert_eq!(back.inertia, t.inertia);
    }

    #[test]
    fn bad_input_names_the_field() {
        let cases: Vec<(String, &str)> = vec![
            (GOOD.replace("mass = 3.0", "mass = -3.0"), "mass"),
            (GOOD.replace("mass = 3.0", "mass = 0.0"), "mass"),
            (GOOD.replace("mass = 3.0", "mass = nan"), "mass"),
            (GOOD.replace("mass = 3.0", "mass = inf"), "mass"),
            (GOOD.replace("mass = 3.0\n", ""), "mass"),
            (GOOD.replace("[0, 0.052, 0]", "[0.01, 0.052, 0]"), "inertia"),
            (GOOD.replace("[0, 0, 0.08]", "[0, 0, -0.08]"), "inertia"),
            (
                GOOD.replace("name = \"quad\"", "name = \"quad\"\ncolour = \"red\""),
                "colour",
            ),
            (
                GOOD.replace("thrust_coefficient = 0.01", "thrust_coefficient = 0.0"),
                "layout.thrust_coefficient",
            ),
            (
                GOOD.replace("drag_coefficient = 0.002", "drag_coefficient = 0.0"),
                "layout.drag_coefficient",
            ),
            (
                GOOD.replace("thrust_max = 15.0", "thrust_max = 15.0\nthrust_min = 20.0"),
                "rotor[1].thrust_min",
            ),
            (
                GOOD.replace("arm_length = 0.525", "arm_length = 0.0"),
                "layout.arm_length",
            ),
            (GOOD.replace("n = 4", "n = 0"), "layout.n"),
            (
                GOOD.replace("n = 4", "n = 4\ndirections = [1, 1]"),
                "layout.directions",
            ),
        ];
        for (text, field) in cases {
            let e = err(&text);
            assert_eq!(e.field(), field, "{e}");
        }
    }

    #[test]
    fn explicit_rotor_rules() {
        let rotor = |x: f64, dir: i8| Rotor {
            position: [x, 0.0, 0.0],
            axis: [0.0, 0.0, 2.0],
            thrust_coefficient: 1.0,
            drag_coefficient: 0.1,
            direction: dir,
            thrust_min: 0.0,
            thrust_max: f64::INFINITY,
        };
        let j = Matrix3::identity();
        assert_eq!(
            Platform::new("p", 1.0, j, 9.81, vec![])
                .unwrap_err()
                .field(),
            "rotor"
        );
        assert_eq!(
            Platform::new("p", 1.0, j, 9.81, vec![rotor(1.0, 2)])
                .unwrap_err()
                .field(),
            "rotor[1].direction"
        );
        assert_eq!(
            Platform::new("p", 1.0, j, 9.81, vec![rotor(1.0, 1), rotor(1.0, 1)])
                .unwrap_err()
                .field(),
            "rotor[2].position"
        );
        // A coaxial counter-rotating pair is a valid design.
        assert!(Platform::new("p", 1.0, j, 9.81, vec![rotor(1.0, 1), rotor(1.0, -1)]).is_ok());
        let mut zero_axis = rotor(1.0, 1);
        zero_axis.axis = [0.0; 3];
        assert_eq!(
            Platform::new("p", 1.0, j, 9.81, vec![zero_axis])
                .unwrap_err()
                .field(),
            "rotor[1].axis"
        );
        // Fewer than four rotors is valid input (outside the thesis class, reported by the analysis).
        let p = Platform::new("p", 1.0, j, 9.81, vec![rotor(1.0, 1), rotor(-1.0, -1)]).unwrap();
        assert_eq!(p.n(), 2);
        assert!(
            (p.rotors[0].axis() - Vector3::z()).norm() < 1e-15,
            "axis normalised"
        );
    }

    #[test]
    fn failing_rotors_removes_them() {
        let p = Platform::thesis_quadrotor();
        let q = p.without_rotors(&[3]).unwrap();
        assert_eq!(q.n(), 3);
        assert_eq!(q.rotors[2], p.rotors[3]);
        assert_eq!(p.without_rotors(&[5]).unwrap_err().field(), "fail");
    }

    #[test]
    fn theta_follows_2_3() {
        let mut l = Layout {
            n: 6,
            arm_length: 1.0,
            phi_deg: 60.0,
            alpha_deg: 0.0,
            beta_deg: 0.0,
            thrust_coefficient: 1.0,
            drag_coefficient: 1.0,
            directions: None,
            thrust_min: 0.0,
            thrust_max: 1.0,
        };
        // θ_1 = 0 (odd i: no φ shift), θ_2 = 60° − 60° = 0 → the Y shape pairs rotors 1 and 2.
        assert!(l.theta(1).abs() < 1e-15);
        assert!(l.theta(2).abs() < 1e-12);
        l.phi_deg = 0.0;
        assert!((l.theta(2) - std::f64::consts::PI / 3.0).abs() < 1e-15);
    }

    /// J is accepted across the supported scale [1e-12, 1e9] kg m² of its eigenvalues, at both ends.
    #[test]
    fn inertia_is_accepted_at_both_ends_of_the_supported_scale() {
        for c in [1e-11, 1.0, 1e8] {
            let j = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)) * c;
            assert!(
                validate_inertia(&j).is_ok(),
                "{c:e}: {:?}",
                validate_inertia(&j)
            );
        }
        // Negative controls: just outside each end.
        for c in [1e-13, 1e9] {
            let j = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0)) * c;
            assert_eq!(validate_inertia(&j).unwrap_err().field(), "inertia");
        }
    }

    /// (2.3): explicit directions k_i are given to the rotors in order.
    #[test]
    fn layout_directions_go_to_the_rotors_in_order() {
        let layout = Layout {
            n: 4,
            arm_length: 0.5,
            phi_deg: 0.0,
            alpha_deg: 0.0,
            beta_deg: 0.0,
            thrust_coefficient: 0.01,
            drag_coefficient: 0.002,
            directions: Some(vec![1, 1, -1, -1]),
            thrust_min: 0.0,
            thrust_max: f64::INFINITY,
        };
        let k: Vec<i8> = layout
            .rotors()
            .unwrap()
            .iter()
            .map(|r| r.direction)
            .collect();
        assert_eq!(k, vec![1, 1, -1, -1]);
    }

    /// The reduced platform says which rotors failed (reports show this name).
    /// The key of an error inside a multi-byte character: the byte offset steps back to the
    /// character's start (byte 9 is the second byte of "é").
    #[test]
    fn key_at_steps_back_to_a_character_boundary() {
        let text = "name = \"é\"\nmass = 1";
        assert!(!text.is_char_boundary(9));
        assert_eq!(key_at(text, 9).as_deref(), Some("name"));
        assert_eq!(key_at(text, text.len() - 1).as_deref(), Some("mass"));
    }

    #[test]
    fn without_rotors_names_the_failed_rotors() {
        let p = Platform::thesis_quadrotor().without_rotors(&[2]).unwrap();
        assert_eq!(p.n(), 3);
        assert!(p.name.contains("[2] failed"), "{}", p.name);
        assert!(p.name.starts_with(&Platform::thesis_quadrotor().name));
    }
}
