//! The hierarchical hover controller of Ch. 5 (Michieletto et al.), generic over the scalar.
//!
//! Position controller (5.4)–(5.6) → attitude controller (5.8)–(5.10) → wrench mapper (5.11)–(5.17),
//! plus Lee's alternative moment (5.24), the decomposition (5.19)–(5.21) of the applied force, and the
//! desired angular velocity (D.6). Where the printed formula and the text's promise differ, the
//! printed form lives in [`as_printed`] for the audit and the working code uses the form the
//! derivation supports (each place says which equation and why).
//!
//! [`HoverController::control`] is the allocation-free hot path; [`HoverController::evaluate`]
//! returns every intermediate for the audit and the plots.

use nalgebra::{DVector, Matrix3, Vector3};

use crate::allocation::Allocation;
use crate::dynamics::Plant;
use crate::gains::Gains;
use crate::platform::{MAX_ROTORS, Platform};
use crate::scalar::{Real, lift};
use crate::so3::vee;
use crate::state::{PinvMatrix, RotorVector, State, by_rotor_count};

/// Prop 4.2, (4.9), (5.2): the hover direction, b̂ ∈ ker F2 with F1 b̂ ≠ 0 and d* = F1 b̂ / ‖F1 b̂‖.
#[derive(Clone, Debug, PartialEq)]
pub struct HoverDirection {
    /// b̂, unit, in ℝⁿ.
    pub b_hat: DVector<f64>,
    /// d*, the preferential direction in the body frame.
    pub d_star: Vector3<f64>,
    /// ‖F1 b̂‖.
    pub f1_b_norm: f64,
}

impl HoverDirection {
    /// The hover direction from a given b̂ (normalised here); `None` if F1 b̂ = 0.
    pub fn from_b_hat(alloc: &Allocation, b_hat: DVector<f64>) -> Option<Self> {
        let b_hat = b_hat.normalize();
        let f1b = &alloc.f1 * &b_hat;
        let norm = f1b.norm();
        let scale = alloc.f1.norm().max(f64::MIN_POSITIVE);
        (norm > 1e-9 * scale).then(|| HoverDirection {
            d_star: Vector3::new(f1b[0], f1b[1], f1b[2]) / norm,
            b_hat,
            f1_b_norm: norm,
        })
    }

    /// A default b̂: the projection of the balanced input 𝟙 onto ker F2 (every rotor working alike),
    /// or, if that projection vanishes or gives no force, the kernel basis vector with the largest
    /// ‖F1 b‖; its sign makes Σ b̂_i ≥ 0 (nonnegative thrust where possible). `None` when the platform
    /// is outside the class of Sec. 5.1 (no kernel direction with F1 b̂ ≠ 0). For dim ker F2 > 1 the
    /// simulator uses the margin-maximising [`HoverDirection::preferential`] instead.
    pub fn default_for(alloc: &Allocation) -> Option<Self> {
        let kernel = crate::allocation::kernel_basis(&alloc.f2);
        if kernel.ncols() == 0 {
            return None;
        }
        let ones = DVector::from_element(alloc.n(), 1.0);
        let projected = &kernel * (kernel.transpose() * &ones);
        let candidates =
            std::iter::once(projected).chain(kernel.column_iter().map(|c| c.into_owned()));
        let mut best: Option<HoverDirection> = None;
        for (k, mut b) in candidates.enumerate() {
            if b.norm() < 1e-9 {
                continue;
            }
            if b.sum() < 0.0 {
                b = -b;
            }
            if let Some(h) = HoverDirection::from_b_hat(alloc, b) {
                if k == 0 {
                    return Some(h);
                }
                if best.as_ref().is_none_or(|bh| h.f1_b_norm > bh.f1_b_norm) {
                    best = Some(h);
                }
            }
        }
        best
    }

    /// (4.6)–(4.9), (5.2): the preferential direction the simulator flies with. For dim ker F2 ≤ 1 it is
    /// [`HoverDirection::default_for`] (bit for bit: b̂ is then unique up to sign). For dim ker F2 ≥ 2,
    /// b̂ is the hover point of the margin LP of (4.8) in [`crate::analysis::hover_direction`]: the unit
    /// b̂ ∈ ker F2 whose hover input δ b̂ lies farthest (as a fraction of each rotor's range) from the
    /// thrust limits, searched over the sphere of admissible d* (not re-coded here); the default competes
    /// as one more candidate and the larger margin wins. If the search finds nothing (rank F2 < 3, or
    /// the weight cannot be carried), the default is returned, as before.
    ///
    /// What changes in the thesis when dim ker F2 ≥ 2:
    /// - *Uniqueness of d\* after (4.9)* ("determined solely by the platform's characteristics …
    ///   independent of the specific hovering configuration"): d* is then one point of a sphere in 𝔉_B
    ///   (dim 𝔉_B − 1 free parameters). Which point is a choice; here it depends on m g and the thrust
    ///   limits through the margin, and the max-margin optimum need not be unique either (the LP's
    ///   optimal face can be a set; the interior-point solver returns one point of it).
    /// - *Remark 2* ("this force lies in 𝔉_A ∩ 𝔉_B^⊥ … where there is no control authority"): the mapper
    ///   (5.11)–(5.17) still uses the one column b̂, so the spurious force P*⊥ R F1 F2† τ_r is only
    ///   orthogonal to d*; when dim 𝔉_B ≥ 2 it can have a component in 𝔉_B ∩ d*^⊥, a direction the
    ///   platform *could* produce without moment but this mapper does not use.
    pub fn preferential(platform: &Platform, alloc: &Allocation) -> Option<Self> {
        if alloc.kernel_dim() <= 1 {
            return Self::default_for(alloc);
        }
        let lp = crate::analysis::hover_direction(platform, alloc)
            .and_then(|h| Self::from_b_hat(alloc, h.b_hat));
        let default = Self::default_for(alloc);
        // The LP search over d* is a pattern search (best found, not a certified optimum): on the intact
        // Y hexarotor it ends 1.1e-4 below the projection of 𝟙, so the default competes as one more
        // candidate and the larger margin wins (ties: the LP point).
        let limits = crate::analysis::InputLimits::of(platform);
        let margin = |h: &Self| {
            let u = &h.b_hat * h.hover_scale(platform);
            limits.margin(&u).0
        };
        match (lp, default) {
            (Some(l), Some(d)) if margin(&d) > margin(&l) => Some(d),
            (Some(l), _) => Some(l),
            (None, d) => d,
        }
    }

    /// (4.7): δ = m g / ‖F1 b̂‖, so that the hover input is u = δ b̂.
    pub fn hover_scale(&self, platform: &Platform) -> f64 {
        platform.mass * platform.gravity / self.f1_b_norm
    }
}

/// R_b, the rotation taking d* to e3 (Sec. 5.3.1), in the form the text promises: Rodrigues' formula
/// with the UNIT axis r̂ = (d* × e3)/‖d* × e3‖ and the full angle θ = arccos⟨d*, e3⟩, so that R_b d* = e3.
/// (The printed form, [`as_printed::rb`], uses the unnormalised r and θ_min = min(θ, π − θ), which is
/// a rotation only when d* ⊥ e3 or d* ∥ e3, and maps d* to e3 only when θ ≤ π/2.)
pub fn rb_rotation(d_star: &Vector3<f64>) -> Matrix3<f64> {
    let d = d_star.normalize();
    let e3 = Vector3::z();
    let axis = d.cross(&e3);
    let (s, c) = (axis.norm(), d.dot(&e3));
    if s < 1e-12 {
        // d* = ±e3: the identity, or a half turn about e1 (which maps −e3 to e3).
        return if c > 0.0 {
            Matrix3::identity()
        } else {
            Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, -1.0))
        };
    }
    let k = crate::so3::skew(&axis);
    // I + S(a) + S(a)² (1 − c)/s² with a = d* × e3 is Rodrigues' formula for unit axis a/s and angle θ.
    Matrix3::identity() + k + k * k * ((1.0 - c) / (s * s))
}

/// Degenerate situations the controller met, each with a defined outcome (never a silent NaN).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ControlFlags {
    /// ‖f_r‖ ≈ 0 (a free-fall reference): f̂_r is undefined; the current thrust direction R d* is used.
    pub reference_force_vanishes: bool,
    /// f̂_r ∥ R_r e1: the heading gives no frame (D.8 needs |r̂1ᵀ f̂_r| ≤ δ < 1); the heading that keeps
    /// the current yaw is used instead (or, if that too is parallel, the world axis least aligned with f̂_r).
    pub heading_parallel_to_force: bool,
}

impl ControlFlags {
    /// True if any flag is raised.
    pub fn any(&self) -> bool {
        self.reference_force_vanishes || self.heading_parallel_to_force
    }
}

/// A constant reference: position p_r and heading r̂1 = R_r e1 (only R_r e1 enters the law, via (5.5)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reference<T: Real> {
    /// p_r.
    pub position: Vector3<T>,
    /// r̂1 = R_r e1, unit.
    pub heading: Vector3<T>,
}

impl Reference<f64> {
    /// Hover at `position` with heading e1 (as in (7.7), (7.8) and Sec. 7.3.3).
    pub fn hover_at(position: Vector3<f64>) -> Self {
        Reference {
            position,
            heading: Vector3::x(),
        }
    }

    /// The reference in another scalar.
    pub fn cast<U: Real>(&self) -> Reference<U> {
        Reference {
            position: self.position.map(lift),
            heading: self.heading.map(lift),
        }
    }
}

/// Which attitude law produces τ_r.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AttitudeLaw {
    /// τ_r = ω × Jω − K_R e_R − K_ω ω (5.10), the law the thesis analyses.
    #[default]
    Thesis,
    /// Lee's τ̃_r (5.24) with the feed-forward in ω_d, ω̇_d.
    Lee,
}

/// (5.4): f_r = −K_p e_p − K_v v + m g e3.
#[inline(always)]
pub fn reference_force<T: Real>(
    gains: &ScalarGains<T>,
    mass: T,
    gravity: T,
    e_p: &Vector3<T>,
    v: &Vector3<T>,
) -> Vector3<T> {
    Vector3::new(T::zero(), T::zero(), mass * gravity) - e_p * gains.kp - v * gains.kv
}

/// Relative size below which ‖f_r‖ counts as zero.
const FORCE_EPS: f64 = 1e-9;
/// Below this ‖f̂_r × r̂1‖ the heading counts as parallel to the force.
const HEADING_EPS: f64 = 1e-9;

/// (5.5), (D.1): R_w = [w1 w2 w3] with w3 = f̂_r, in the form of App. D: w2 = (w3 × r̂1)/‖w3 × r̂1‖,
/// w1 = w2 × w3. (The printed (5.5) omits the normalisation and is not a rotation unless r̂1 ⊥ f̂_r;
/// see [`as_printed::rw`].) `fallback_w3` is used when f_r vanishes; `fallback_heading` (evaluated only
/// then) when f̂_r ∥ r̂1 — the controller passes the heading that keeps the current yaw, so R_d stays
/// continuous instead of jumping between canonical axes.
#[inline]
pub fn heading_frame<T: Real>(
    f_r: &Vector3<T>,
    heading: &Vector3<T>,
    fallback_w3: &Vector3<T>,
    fallback_heading: impl FnOnce() -> Vector3<T>,
    scale: T,
    flags: &mut ControlFlags,
) -> Matrix3<T> {
    let norm = f_r.norm();
    let w3 = if norm > scale * lift::<T>(FORCE_EPS) {
        f_r / norm
    } else {
        flags.reference_force_vanishes = true;
        *fallback_w3
    };
    let mut w2 = w3.cross(heading);
    let w2_norm = w2.norm();
    if w2_norm > lift::<T>(HEADING_EPS) {
        w2 /= w2_norm;
    } else {
        flags.heading_parallel_to_force = true;
        w2 = w3.cross(&fallback_heading());
        let n = w2.norm();
        if n > lift::<T>(1e-3) {
            w2 /= n;
        } else {
            // The canonical axis least aligned with w3 always gives a well-conditioned cross product.
            let (ax, ay, az) = (w3.x.abs(), w3.y.abs(), w3.z.abs());
            let axis = if ax <= ay && ax <= az {
                Vector3::x()
            } else if ay <= az {
                Vector3::y()
            } else {
                Vector3::z()
            };
            w2 = w3.cross(&axis).normalize();
        }
    }
    let w1 = w2.cross(&w3);
    Matrix3::from_columns(&[w1, w2, w3])
}

/// (5.8): Ψ(R, R_d) = ½ Tr[I₃ − R_dᵀ R].
#[inline(always)]
pub fn attitude_error_function<T: Real>(r: &Matrix3<T>, r_d: &Matrix3<T>) -> T {
    // Tr(R_dᵀ R) = Σ_ij (R_d)_ij R_ij: no matrix product needed.
    let tr = r_d.component_mul(r).sum();
    (lift::<T>(3.0) - tr) * lift::<T>(0.5)
}

/// (5.9): e_R = ½ S⁻¹(R_dᵀ R − Rᵀ R_d).
#[inline(always)]
pub fn attitude_error<T: Real>(r: &Matrix3<T>, r_d: &Matrix3<T>) -> Vector3<T> {
    // vee already takes the skew part ½(M − Mᵀ), which is exactly ½(R_dᵀR − RᵀR_d). M = R_dᵀR entry by
    // entry, (R_dᵀR)_ij = column i of R_d · column j of R summed in the order of the matrix product (the
    // same bits), so that the three diagonal entries vee never reads are not computed (30 flops, not 45).
    let m = |i: usize, j: usize| {
        r_d[(0, i)] * r[(0, j)] + r_d[(1, i)] * r[(1, j)] + r_d[(2, i)] * r[(2, j)]
    };
    vee(&Matrix3::from_fn(
        |i, j| if i == j { T::zero() } else { m(i, j) },
    ))
}

/// (C.7): e_ω = ω − Rᵀ R_d ω_d.
#[inline(always)]
pub fn angular_velocity_error<T: Real>(
    r: &Matrix3<T>,
    r_d: &Matrix3<T>,
    omega: &Vector3<T>,
    omega_d: &Vector3<T>,
) -> Vector3<T> {
    omega - r.transpose() * (r_d * omega_d)
}

/// (C.2), (C.3): C(R_dᵀ R) = ½ (Tr[Rᵀ R_d] I − Rᵀ R_d), so that ė_R = C e_ω.
pub fn attitude_error_rate_matrix<T: Real>(r: &Matrix3<T>, r_d: &Matrix3<T>) -> Matrix3<T> {
    let rt_rd = r.transpose() * r_d;
    (Matrix3::identity() * rt_rd.trace() - rt_rd) * lift::<T>(0.5)
}

/// (5.10): τ_r = ω × J ω − K_R e_R − K_ω ω.
#[inline(always)]
pub fn reference_moment<T: Real>(
    gains: &ScalarGains<T>,
    plant: &Plant<T>,
    omega: &Vector3<T>,
    e_r: &Vector3<T>,
) -> Vector3<T> {
    omega.cross(&plant.inertia_times(omega)) - e_r * gains.kr - omega * gains.kw
}

/// (5.24): Lee's τ̃_r = ω × Jω − K_R e_R − K_ω e_ω − J(ω × Rᵀ R_d ω_d − Rᵀ R_d ω̇_d).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn lee_reference_moment<T: Real>(
    gains: &ScalarGains<T>,
    inertia: &Matrix3<T>,
    r: &Matrix3<T>,
    r_d: &Matrix3<T>,
    omega: &Vector3<T>,
    e_r: &Vector3<T>,
    omega_d: &Vector3<T>,
    omega_d_dot: &Vector3<T>,
) -> Vector3<T> {
    let rt_rd = r.transpose() * r_d;
    let e_w = omega - rt_rd * omega_d;
    omega.cross(&(inertia * omega))
        - e_r * gains.kr
        - e_w * gains.kw
        - inertia * (omega.cross(&(rt_rd * omega_d)) - rt_rd * omega_d_dot)
}

/// (6.3), (D.6): ω_d = R_dᵀ [I₃ + (r̂1ᵀ w3)/‖w3 × r̂1‖² w3 r̂1ᵀ] (w3 × ẇ3), with w3 = f̂_r and
/// ẇ3 = (I − f̂_r f̂_rᵀ) ḟ_r / ‖f_r‖ (D.10, read as the derivative of the unit vector), for a constant R_b and
/// a constant heading r̂1.
pub fn desired_angular_velocity<T: Real>(
    r_d: &Matrix3<T>,
    f_r: &Vector3<T>,
    f_r_dot: &Vector3<T>,
    heading: &Vector3<T>,
) -> Vector3<T> {
    let norm = f_r.norm();
    let w3 = f_r / norm;
    let w3_dot = (f_r_dot - w3 * w3.dot(f_r_dot)) / norm;
    let c = w3.cross(heading).norm_squared();
    let m = Matrix3::identity() + w3 * heading.transpose() * (heading.dot(&w3) / c);
    r_d.transpose() * (m * w3.cross(&w3_dot))
}

/// The four gains as scalars of type T.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScalarGains<T: Real> {
    pub kp: T,
    pub kv: T,
    pub kr: T,
    pub kw: T,
}

impl<T: Real> From<&Gains> for ScalarGains<T> {
    fn from(g: &Gains) -> Self {
        ScalarGains {
            kp: lift(g.kp),
            kv: lift(g.kv),
            kr: lift(g.kr),
            kw: lift(g.kw),
        }
    }
}

/// Every intermediate of one controller evaluation.
#[derive(Clone, Copy, Debug)]
pub struct ControlTerms<T: Real> {
    /// e_p = p − p_r.
    pub e_p: Vector3<T>,
    /// f_r (5.4).
    pub f_r: Vector3<T>,
    /// R_w (5.5), App. D form.
    pub r_w: Matrix3<T>,
    /// R_d = R_w R_b (5.6).
    pub r_d: Matrix3<T>,
    /// Ψ(R, R_d) (5.8).
    pub psi: T,
    /// e_R (5.9).
    pub e_r: Vector3<T>,
    /// τ_r (5.10) or τ̃_r (5.24).
    pub tau_r: Vector3<T>,
    /// u_τ = F2† τ_r (5.14).
    pub u_tau: RotorVector<T>,
    /// c of (5.17).
    pub c: T,
    /// u_r = u_τ + b̂ c (5.12), (5.15).
    pub u_r: RotorVector<T>,
    /// R F1 u_r, the applied control force in the world frame.
    pub applied_force: Vector3<T>,
    /// P* f_r, the part of f_r along R d*.
    pub projected_force: Vector3<T>,
    /// X = P* f_r − f_r (5.20).
    pub misalignment: Vector3<T>,
    /// P*⊥ R F1 F2† τ_r (5.21).
    pub spurious_force: Vector3<T>,
    /// Degenerate cases met.
    pub flags: ControlFlags,
}

/// The controller with every per-platform constant precomputed in the scalar T.
#[derive(Clone, Copy, Debug)]
pub struct HoverController<T: Real> {
    /// The plant it controls (m, g, J, F1, F2, limits).
    pub plant: Plant<T>,
    /// k_p, k_v, k_R, k_ω.
    pub gains: ScalarGains<T>,
    /// F2†, zero-padded.
    pub f2_pinv: PinvMatrix<T>,
    /// F1 F2† (3 × 3).
    pub f1_f2_pinv: Matrix3<T>,
    /// b̂, zero-padded.
    pub b_hat: RotorVector<T>,
    /// d*.
    pub d_star: Vector3<T>,
    /// ‖F1 b̂‖.
    pub f1_b_norm: T,
    /// R_b (derivation form, [`rb_rotation`]).
    pub r_b: Matrix3<T>,
    /// Which attitude law.
    pub law: AttitudeLaw,
}

impl HoverController<f64> {
    /// The thesis controller for `platform` with hover direction `hover` and `gains`.
    pub fn new(
        platform: &Platform,
        alloc: &Allocation,
        hover: &HoverDirection,
        gains: &Gains,
    ) -> Self {
        let n = platform.n();
        let mut f2_pinv = PinvMatrix::zeros();
        let mut b_hat = RotorVector::zeros();
        for i in 0..n.min(MAX_ROTORS) {
            for c in 0..3 {
                f2_pinv[(i, c)] = alloc.f2_pinv[(i, c)];
            }
            b_hat[i] = hover.b_hat[i];
        }
        let plant = Plant::new(platform, alloc);
        HoverController {
            plant,
            gains: gains.into(),
            f2_pinv,
            f1_f2_pinv: plant.f1 * f2_pinv,
            b_hat,
            d_star: hover.d_star,
            f1_b_norm: hover.f1_b_norm,
            r_b: rb_rotation(&hover.d_star),
            law: AttitudeLaw::Thesis,
        }
    }

    /// The controller for the thesis platform and gains (7.6), with b̂ = ½[1 1 1 1] (7.4).
    pub fn thesis() -> Self {
        let p = Platform::thesis_quadrotor();
        let a = Allocation::new(&p);
        let h = HoverDirection::default_for(&a).expect("the thesis platform is hoverable");
        HoverController::new(&p, &a, &h, &Gains::THESIS)
    }

    /// The same controller in another scalar.
    pub fn cast<U: Real>(&self) -> HoverController<U> {
        HoverController {
            plant: self.plant.cast(),
            gains: ScalarGains {
                kp: lift(self.gains.kp),
                kv: lift(self.gains.kv),
                kr: lift(self.gains.kr),
                kw: lift(self.gains.kw),
            },
            f2_pinv: self.f2_pinv.map(lift),
            f1_f2_pinv: self.f1_f2_pinv.map(lift),
            b_hat: self.b_hat.map(lift),
            d_star: self.d_star.map(lift),
            f1_b_norm: lift(self.f1_b_norm),
            r_b: self.r_b.map(lift),
            law: self.law,
        }
    }

    /// The same controller with other gains.
    pub fn with_gains(mut self, gains: &Gains) -> Self {
        self.gains = gains.into();
        self
    }
}

impl<T: Real> HoverController<T> {
    /// (5.4)–(5.6): R_d = R_w R_b and f_r for a state: the position controller.
    #[inline]
    pub fn desired_attitude(
        &self,
        s: &State<T>,
        reference: &Reference<T>,
        flags: &mut ControlFlags,
    ) -> (Vector3<T>, Matrix3<T>) {
        let e_p = s.p - reference.position;
        let f_r = reference_force(&self.gains, self.plant.mass, self.plant.gravity, &e_p, &s.v);
        let thrust_dir = s.r * self.d_star;
        // Degenerate heading: keep the current yaw, i.e. the w1 for which R_d = R, R (R_bᵀ e1).
        let keep_yaw = || s.r * self.r_b.row(0).transpose();
        let r_w = heading_frame(
            &f_r,
            &reference.heading,
            &thrust_dir,
            keep_yaw,
            self.plant.mass * self.plant.gravity,
            flags,
        );
        (f_r, r_w * self.r_b)
    }

    /// (5.11), (5.12)–(5.17): the wrench mapper, w_r = [Rᵀf_r; τ_r] ↦ u_r = F2† τ_r + b̂ c with
    /// c = (f_r − R F1 F2† τ_r)ᵀ R d* / ‖F1 b̂‖.
    #[inline(always)]
    pub fn wrench_mapper(
        &self,
        r: &Matrix3<T>,
        f_r: &Vector3<T>,
        tau_r: &Vector3<T>,
    ) -> (RotorVector<T>, T) {
        let thrust_dir = r * self.d_star;
        let residual = f_r - r * (self.f1_f2_pinv * tau_r);
        let c = residual.dot(&thrust_dir) / self.f1_b_norm;
        let u = by_rotor_count!(self.rotors(), n => {
            let mut u = self.moment_input_over(n, tau_r);
            for i in 0..n {
                u[i] += self.b_hat[i] * c;
            }
            u
        });
        (u, c)
    }

    /// (5.14): u_τ = F2† τ_r over the n rotors; the padding stays exactly zero. Row i is summed in the
    /// order of the matrix product (the same bits as `f2_pinv * tau_r`), but over 4 rows on a quadrotor,
    /// not the 12 of the padded type.
    #[inline(always)]
    pub fn moment_input(&self, tau_r: &Vector3<T>) -> RotorVector<T> {
        by_rotor_count!(self.rotors(), n => self.moment_input_over(n, tau_r))
    }

    /// (5.14) over the first `n` rotors (n ≤ [`MAX_ROTORS`]): the body of [`Self::moment_input`].
    #[inline(always)]
    fn moment_input_over(&self, n: usize, tau_r: &Vector3<T>) -> RotorVector<T> {
        let p = &self.f2_pinv;
        let mut u = RotorVector::zeros();
        for i in 0..n {
            u[i] = p[(i, 0)] * tau_r[0] + p[(i, 1)] * tau_r[1] + p[(i, 2)] * tau_r[2];
        }
        u
    }

    /// n, the number of rotors (entries of a [`RotorVector`] that count).
    #[inline(always)]
    pub fn rotors(&self) -> usize {
        self.plant.n.min(MAX_ROTORS)
    }

    /// The hot path of the thesis law: u_r for state `s`, nothing else computed, no allocation.
    #[inline]
    pub fn control(&self, s: &State<T>, reference: &Reference<T>) -> RotorVector<T> {
        let mut flags = ControlFlags::default();
        let (f_r, r_d) = self.desired_attitude(s, reference, &mut flags);
        let e_r = attitude_error(&s.r, &r_d);
        let tau_r = reference_moment(&self.gains, &self.plant, &s.omega, &e_r);
        self.wrench_mapper(&s.r, &f_r, &tau_r).0
    }

    /// The hot path of Lee's law (5.24), given ω_d and ω̇_d.
    #[inline]
    pub fn control_lee(
        &self,
        s: &State<T>,
        reference: &Reference<T>,
        omega_d: &Vector3<T>,
        omega_d_dot: &Vector3<T>,
    ) -> RotorVector<T> {
        let mut flags = ControlFlags::default();
        let (f_r, r_d) = self.desired_attitude(s, reference, &mut flags);
        let e_r = attitude_error(&s.r, &r_d);
        let tau_r = lee_reference_moment(
            &self.gains,
            &self.plant.inertia,
            &s.r,
            &r_d,
            &s.omega,
            &e_r,
            omega_d,
            omega_d_dot,
        );
        self.wrench_mapper(&s.r, &f_r, &tau_r).0
    }

    /// Every intermediate of one evaluation (thesis law unless `lee_feedforward` gives (ω_d, ω̇_d)).
    pub fn evaluate(
        &self,
        s: &State<T>,
        reference: &Reference<T>,
        lee_feedforward: Option<(Vector3<T>, Vector3<T>)>,
    ) -> ControlTerms<T> {
        let mut flags = ControlFlags::default();
        let e_p = s.p - reference.position;
        let (f_r, r_d) = self.desired_attitude(s, reference, &mut flags);
        let r_w = r_d * self.r_b.transpose();
        let psi = attitude_error_function(&s.r, &r_d);
        let e_r = attitude_error(&s.r, &r_d);
        let tau_r = match lee_feedforward {
            None => reference_moment(&self.gains, &self.plant, &s.omega, &e_r),
            Some((w_d, w_d_dot)) => lee_reference_moment(
                &self.gains,
                &self.plant.inertia,
                &s.r,
                &r_d,
                &s.omega,
                &e_r,
                &w_d,
                &w_d_dot,
            ),
        };
        let u_tau = self.moment_input(&tau_r);
        let (u_r, c) = self.wrench_mapper(&s.r, &f_r, &tau_r);
        let applied_force = s.r * self.plant.body_wrench(&u_r).0;
        let thrust_dir = s.r * self.d_star;
        let projected_force = thrust_dir * thrust_dir.dot(&f_r);
        let moment_force = s.r * (self.f1_f2_pinv * tau_r);
        let spurious_force = moment_force - thrust_dir * thrust_dir.dot(&moment_force);
        ControlTerms {
            e_p,
            f_r,
            r_w,
            r_d,
            psi,
            e_r,
            tau_r,
            u_tau,
            c,
            u_r,
            applied_force,
            projected_force,
            misalignment: projected_force - f_r,
            spurious_force,
            flags,
        }
    }

    /// (6.4): ḟ_r = −K_p v − K_v v̇ given the acceleration v̇.
    pub fn reference_force_rate(&self, v: &Vector3<T>, v_dot: &Vector3<T>) -> Vector3<T> {
        -(v * self.gains.kp) - v_dot * self.gains.kv
    }
}

/// The formulas exactly as printed, kept for the audit to compare with the working forms.
pub mod as_printed {
    use nalgebra::{Matrix3, Vector3};

    use crate::so3::skew;

    /// R_b as printed in Sec. 5.3.1: r rᵀ + (I − r rᵀ) cos θ_min + S(r) sin θ_min with r = d* × e3 (not
    /// normalised) and θ_min = min(θ, π − θ), θ = arccos⟨d*, e3⟩.
    pub fn rb(d_star: &Vector3<f64>) -> Matrix3<f64> {
        let r = d_star.cross(&Vector3::z());
        let theta = d_star.dot(&Vector3::z()).clamp(-1.0, 1.0).acos();
        let theta_min = theta.min(std::f64::consts::PI - theta);
        let rrt = r * r.transpose();
        rrt + (Matrix3::identity() - rrt) * theta_min.cos() + skew(&r) * theta_min.sin()
    }

    /// (5.5) as printed: R_w = [(w3 × w1) × w3, w3 × w1, w3] with w1 = R_r e1 and w3 = f̂_r (no normalisation).
    pub fn rw(f_r_hat: &Vector3<f64>, heading: &Vector3<f64>) -> Matrix3<f64> {
        let w3 = *f_r_hat;
        let c2 = w3.cross(heading);
        Matrix3::from_columns(&[c2.cross(&w3), c2, w3])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::so3::exp_so3;

    /// The thesis quadrotor with rotor 1's c_f 20 % larger (3 kg): F1 F2† τ_r then has a component
    /// along d*, which the symmetric platform hides.
    fn asymmetric() -> (Allocation, HoverController<f64>) {
        let thesis = Platform::thesis_quadrotor();
        let mut rotors = thesis.rotors.clone();
        rotors[0].thrust_coefficient *= 1.2;
        let p = Platform::new("asymmetric", 3.0, thesis.inertia, thesis.gravity, rotors).unwrap();
        let alloc = Allocation::new(&p);
        let hover = HoverDirection::default_for(&alloc).unwrap();
        let c = HoverController::new(&p, &alloc, &hover, &Gains::THESIS);
        (alloc, c)
    }

    /// A b̂ gives a hover direction unless ‖F1 b̂‖ ≤ 1e-9 ‖F1‖, a threshold relative to F1: on four
    /// upright rotors (F1 = c_f e3 𝟙ᵀ) a b̂ with Σ b̂ = 2e-7 has ‖F1 b̂‖ = 1e-7 ‖F1‖, a direction at
    /// c_f = 0.01 as at c_f = 10⁴ (d⋆ = e3); one in ker F1 (Σ b̂ = 0) is none.
    #[test]
    fn from_b_hat_decides_on_the_force_relative_to_f1() {
        for cf in [0.01, 1e4] {
            let upright = crate::platform::Layout {
                n: 4,
                arm_length: 0.3,
                phi_deg: 0.0,
                alpha_deg: 0.0,
                beta_deg: 0.0,
                thrust_coefficient: cf,
                drag_coefficient: 0.002,
                directions: None,
                thrust_min: 0.0,
                thrust_max: 15.0,
            };
            let p =
                Platform::from_layout("upright", 1.0, Matrix3::identity() * 0.05, 9.81, &upright)
                    .unwrap();
            let alloc = Allocation::new(&p);
            let zero_force = DVector::from_vec(vec![0.5, -0.5, 0.5, -0.5]);
            assert!(HoverDirection::from_b_hat(&alloc, zero_force.clone()).is_none());
            let tiny = zero_force.add_scalar(0.5e-7);
            let h = HoverDirection::from_b_hat(&alloc, tiny).expect("1e-7 ‖F1‖ is a force");
            assert!((h.d_star - Vector3::z()).norm() < 1e-9, "c_f = {cf}");
        }
    }

    /// (5.11)–(5.17): u_r = F2† τ_r + b̂ c realises τ_r (F2 b̂ = 0) and gives the thrust of f_r along
    /// R d*: ⟨R F1 u_r, R d*⟩ = ⟨f_r, R d*⟩, because F1 b̂ = ‖F1 b̂‖ d*. On the symmetric thesis
    /// platform F1ᵀ d* ∝ 𝟙 ∈ ker F2, so F1 F2† τ_r ⊥ d* and the term F1 F2† τ_r of c vanishes; one
    /// rotor with a 20 % larger c_f breaks the symmetry and makes that term count.
    #[test]
    fn wrench_mapper_realises_the_moment_and_the_thrust_along_r_d_star() {
        let (alloc, c) = asymmetric();
        let r = exp_so3(&Vector3::new(0.3, -0.2, 0.5));
        let f_r = Vector3::new(1.0, -2.0, 30.0);
        let tau_r = Vector3::new(0.2, -0.1, 0.05);
        assert!((c.f1_f2_pinv * tau_r).dot(&c.d_star).abs() > 1e-6);
        let (u, _) = c.wrench_mapper(&r, &f_r, &tau_r);
        let u = DVector::from_iterator(4, u.iter().take(4).copied());
        let moment = &alloc.f2 * &u;
        let force = &alloc.f1 * &u;
        let force = r * Vector3::new(force[0], force[1], force[2]);
        assert!((moment - DVector::from_column_slice(tau_r.as_slice())).norm() < 1e-12);
        let axis = r * c.d_star;
        assert!((force.dot(&axis) - f_r.dot(&axis)).abs() < 1e-10 * f_r.norm());
    }

    /// (5.19), (5.21): on a platform where F1 F2† τ_r has a component along d* (one rotor with a 20 %
    /// larger c_f — on the symmetric thesis platform that component is 0 and P*⊥ would be invisible),
    /// the spurious force is the part of R F1 F2† τ_r orthogonal to R d*, and R F1 u_r = f_r + X + it.
    #[test]
    fn the_spurious_force_is_orthogonal_to_r_d_star_on_an_asymmetric_platform() {
        let (_, c) = asymmetric();
        let s = State {
            p: Vector3::new(0.3, -1.0, 2.0),
            v: Vector3::new(0.5, 0.2, -0.1),
            r: exp_so3(&Vector3::new(0.2, 0.1, 0.3)),
            omega: Vector3::new(0.4, -0.3, 0.2),
        };
        let t = c.evaluate(&s, &Reference::hover_at(Vector3::zeros()), None);
        let axis = s.r * c.d_star;
        let moment_force = s.r * (c.f1_f2_pinv * t.tau_r);
        assert!(
            moment_force.dot(&axis).abs() > 1e-6,
            "the test needs a component along R d*"
        );
        assert!(t.spurious_force.dot(&axis).abs() < 1e-12 * moment_force.norm());
        assert!(
            (t.spurious_force - (moment_force - axis * axis.dot(&moment_force))).norm() < 1e-12
        );
        let sum = t.f_r + t.misalignment + t.spurious_force;
        assert!((t.applied_force - sum).norm() < 1e-10 * t.f_r.norm());
    }

    /// The default b̂ when the projection of 𝟙 onto ker F2 vanishes: six rotors on a hexagon, all
    /// spinning the same way and tilted 20° out and in by turns (a radial tilt adds no lever-arm yaw),
    /// so every rotor has the same yaw moment c⁺_τ cos 20° and 𝟙 ∈ Im F2ᵀ. (With one tilt for all, the
    /// hexagon's symmetry would leave no kernel vector with F1 b ≠ 0.) As documented, b̂ is then the kernel basis vector with the largest
    /// ‖F1 b‖: in ker F2, F1 b̂ ≠ 0, and no basis column gives more force.
    #[test]
    fn the_default_direction_falls_back_to_the_strongest_kernel_column() {
        use crate::platform::Rotor;
        use crate::so3::{rot_y, rot_z};
        let rotors: Vec<Rotor> = (0..6)
            .map(|i| {
                let theta = i as f64 * std::f64::consts::TAU / 6.0;
                let beta = if i % 2 == 0 { 20f64 } else { -20.0 }.to_radians();
                let axis = rot_z(theta) * rot_y(beta) * Vector3::z();
                let position = rot_z(theta) * Vector3::x() * 0.4;
                Rotor {
                    position: position.into(),
                    axis: axis.into(),
                    thrust_coefficient: 0.01,
                    drag_coefficient: 0.002,
                    direction: 1,
                    thrust_min: 0.0,
                    thrust_max: f64::INFINITY,
                }
            })
            .collect();
        let j = Matrix3::from_diagonal(&Vector3::new(0.03, 0.03, 0.055));
        let p = Platform::new("same-spin tilted hexarotor", 2.5, j, 9.81, rotors).unwrap();
        let alloc = Allocation::new(&p);
        let kernel = crate::allocation::kernel_basis(&alloc.f2);
        let ones = DVector::from_element(6, 1.0);
        assert!(kernel.ncols() >= 2 && (kernel.transpose() * &ones).norm() < 1e-9);
        let h = HoverDirection::default_for(&alloc).unwrap();
        assert!((&alloc.f2 * &h.b_hat).norm() < 1e-12 && h.f1_b_norm > 0.0);
        let strongest = kernel
            .column_iter()
            .map(|c| (&alloc.f1 * c).norm())
            .fold(0.0, f64::max);
        assert!(
            h.f1_b_norm >= strongest - 1e-12,
            "{} < {strongest}",
            h.f1_b_norm
        );
    }

    /// (5.5)'s fallback when r̂1 and the fallback heading are both ∥ f̂_r: w2 = w3 × a/‖w3 × a‖ with a
    /// the canonical axis least aligned with w3 (here z, |w3_z| the smallest), so R_w stays a
    /// well-conditioned rotation.
    #[test]
    fn heading_frame_falls_back_to_the_axis_least_aligned_with_the_force() {
        let w3 = Vector3::new(0.3f64, 0.9, 0.1).normalize();
        let mut flags = ControlFlags::default();
        let r: Matrix3<f64> = heading_frame(&w3, &w3, &Vector3::z(), || w3, 1.0, &mut flags);
        assert!(flags.heading_parallel_to_force);
        assert!((r.column(2) - w3).norm() < 1e-15);
        assert!(r.column(1).dot(&Vector3::z()).abs() < 1e-15, "{r}");
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
    }

    /// ω_d of (6.3), (D.6) is the body angular velocity of R_d = R_w(f_r, r̂1) (R_b = I) along
    /// f_r(t) = f_r + t ḟ_r: it equals vee(R_dᵀ Ṙ_d) by central differences — with r̂1 not ⊥ f̂_r, so
    /// the (r̂1ᵀw3)/‖w3 × r̂1‖² w3 r̂1ᵀ term counts.
    #[test]
    fn desired_angular_velocity_is_the_rate_of_the_desired_attitude() {
        let f_r = Vector3::new(0.3f64, -0.2, 1.0);
        let f_r_dot = Vector3::new(0.5, 0.4, -0.3);
        let heading = Vector3::new(1.0, 0.2, 0.4).normalize();
        assert!(f_r.normalize().dot(&heading).abs() > 0.3);
        let r_w = |t: f64| -> Matrix3<f64> {
            let mut flags = ControlFlags::default();
            heading_frame(
                &(f_r + f_r_dot * t),
                &heading,
                &Vector3::z(),
                || heading,
                1.0,
                &mut flags,
            )
        };
        let h = 1e-6;
        let rate = r_w(0.0).transpose() * (r_w(h) - r_w(-h)) / (2.0 * h);
        let expected = Vector3::new(rate[(2, 1)], rate[(0, 2)], rate[(1, 0)]);
        let omega_d = desired_angular_velocity(&r_w(0.0), &f_r, &f_r_dot, &heading);
        assert!(
            (omega_d - expected).norm() < 1e-8,
            "{omega_d} vs {expected}"
        );
    }
}
