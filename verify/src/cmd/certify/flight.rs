//! Issue 14, "every certificate passes an independent simulation test": trajectories of the model's
//! simulator (`model::simulation::Simulator::run_from`, the loop `simulate --monte-carlo` flies:
//! 500 Hz zero-order hold, RK–MK4, rotor saturation) from seeded points of a certified set {V ≤ c} —
//! on its boundary V = c, just inside it, and throughout it — must converge, with V non-increasing
//! at every step the simulator logs.
//!
//! The simulator is not the certified system (the certificate is about the continuous-time loop;
//! the simulator holds u over each control period), which is what makes the test independent of the
//! proof; its only input from the certificate is the file's data (platform, gains, reference, R_eq,
//! L, c, λ).

use model::chart::state_at;
use model::controller::Reference;
use model::simulation::{LogRow, Simulator};
use model::so3::{exp_so3, vee};
use model::{Gains, Platform, State};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::Serialize;

use bounds::certify::certificate::Certificate;

/// A certified set {V ≤ c}, V(x) = ‖Lᵀx‖², read from a certificate file's data.
#[derive(Clone, Debug)]
pub struct CertifiedSet {
    /// Lᵀ (upper triangular).
    pub lt: SMatrix<f64, 12, 12>,
    /// The level c.
    pub c: f64,
    /// λ of V̇ ≤ −λV.
    pub lambda: f64,
    /// ρ of the claim ρ² ≤ V ≤ c.
    pub inner_radius: f64,
    /// The chart's base point R_eq.
    pub r_eq: Matrix3<f64>,
    /// The constant reference.
    pub reference: Reference<f64>,
    /// The platform and gains the certificate is about.
    pub platform: Platform,
    pub gains: Gains,
}

fn num(field: &str, s: &str) -> Result<f64, String> {
    s.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| format!("{field}: {s:?} is not a finite number"))
}

impl CertifiedSet {
    /// The set of `cert` (numbers as the file states them; nothing is re-verified here — that is
    /// `hoverproof check`).
    pub fn from_certificate(cert: &Certificate) -> Result<Self, String> {
        if cert.lyapunov_factor.len() != 12 || cert.lyapunov_factor.iter().any(|r| r.len() != 12) {
            return Err("lyapunov_factor: must be 12 × 12".into());
        }
        let mut l = SMatrix::<f64, 12, 12>::zeros();
        for i in 0..12 {
            for j in 0..12 {
                l[(i, j)] = num("lyapunov_factor", &cert.lyapunov_factor[i][j])?;
            }
        }
        let v3 = |f: &str, a: &[String; 3]| -> Result<Vector3<f64>, String> {
            Ok(Vector3::new(num(f, &a[0])?, num(f, &a[1])?, num(f, &a[2])?))
        };
        let mut r_eq = Matrix3::zeros();
        for i in 0..3 {
            for j in 0..3 {
                r_eq[(i, j)] = num("equilibrium_attitude", &cert.equilibrium_attitude[i][j])?;
            }
        }
        let g = |k: usize| num("gains", &cert.gains[k]);
        Ok(CertifiedSet {
            lt: l.transpose(),
            c: num("c", &cert.c)?,
            lambda: num("lambda", &cert.lambda)?,
            inner_radius: num("inner_radius", &cert.inner_radius)?,
            r_eq,
            reference: Reference {
                position: v3("reference_position", &cert.reference_position)?,
                heading: v3("reference_heading", &cert.reference_heading)?,
            },
            platform: Platform::from_toml(&cert.platform_toml).map_err(|e| e.to_string())?,
            gains: Gains {
                kp: g(0)?,
                kv: g(1)?,
                kr: g(2)?,
                kw: g(3)?,
            },
        })
    }

    /// V(x) = ‖Lᵀx‖².
    pub fn v(&self, x: &SVector<f64, 12>) -> f64 {
        (self.lt * x).norm_squared()
    }

    /// x = L⁻ᵀ y (back substitution): the chart point whose whitened coordinates are y.
    pub fn x_of_y(&self, y: &SVector<f64, 12>) -> SVector<f64, 12> {
        bounds::certify::whitened::x_of_y(&self.lt, y)
    }

    /// The state at chart point x (R = R_eq cay(η)).
    pub fn state_at(&self, x: &SVector<f64, 12>) -> State<f64> {
        state_at(&self.reference, &self.r_eq, x)
    }

    /// The chart point of a state: e_p, v, η = vee(Q − Qᵀ)/(1 + tr Q) with Q = R_eqᵀR (the inverse
    /// of cay, valid for rotations by less than π), ω.
    pub fn chart_of(
        &self,
        p: &Vector3<f64>,
        v: &Vector3<f64>,
        r: &Matrix3<f64>,
        w: &Vector3<f64>,
    ) -> SVector<f64, 12> {
        let q = self.r_eq.transpose() * r;
        let eta = vee(&((q - q.transpose()) * 0.5)) * (2.0 / (1.0 + q.trace()));
        let e_p = p - self.reference.position;
        SVector::<f64, 12>::from_iterator(
            e_p.iter()
                .chain(v.iter())
                .chain(eta.iter())
                .chain(w.iter())
                .copied(),
        )
    }

    /// The chart point of a logged row.
    pub fn chart_of_row(&self, row: &LogRow) -> SVector<f64, 12> {
        self.chart_of(
            &Vector3::from(row.p),
            &Vector3::from(row.v),
            &exp_so3(&Vector3::from(row.rotation_vector)),
            &Vector3::from(row.omega),
        )
    }

    /// Whether `sim` flies the certificate's closed loop: the same platform, gains, reference and
    /// chart base point (R_d at rest of the simulator's controller); else why not.
    pub fn matches(&self, sim: &Simulator) -> Result<(), String> {
        if sim.platform.to_toml() != self.platform.to_toml() {
            return Err("the simulator's platform is not the certificate's".into());
        }
        let g = &sim.controller.gains;
        if (g.kp, g.kv, g.kr, g.kw) != (self.gains.kp, self.gains.kv, self.gains.kr, self.gains.kw)
        {
            return Err("the simulator's gains are not the certificate's".into());
        }
        if sim.reference.position != self.reference.position
            || (sim.reference.heading - self.reference.heading).amax() > 1e-15
        {
            return Err("the simulator's reference is not the certificate's".into());
        }
        let chart = model::chart::ChartLoop::new(&sim.controller, &sim.reference);
        if (chart.r_eq - self.r_eq).amax() > 1e-12 {
            return Err(
                "the simulator's hover attitude R_d at rest is not the certificate's R_eq".into(),
            );
        }
        Ok(())
    }
}

/// Where in {V ≤ c} a start lies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum StartKind {
    /// V = c (up to rounding).
    Boundary,
    /// V/c uniform in [0.98, 1).
    NearBoundary,
    /// Uniform in the ellipsoid.
    Interior,
}

/// One flown start.
#[derive(Clone, Debug, Serialize)]
pub struct Flight {
    pub kind: StartKind,
    /// V(0)/c.
    pub v0_over_c: f64,
    /// V at the end / V(0).
    pub v_final_ratio: f64,
    /// The largest V(t_{k+1})/V(t_k) over the logged steps (≤ 1: V never rose).
    pub largest_step_ratio: f64,
    /// The largest V(t_k) / (V(0) e^{−λ t_k}) (≤ 1: the certified decay rate held).
    pub largest_rate_ratio: f64,
    pub diverged: bool,
    pub steps: usize,
}

/// The outcome of flying `n` starts.
#[derive(Clone, Debug, Serialize)]
pub struct FlightReport {
    pub flights: Vec<Flight>,
    /// Simulated duration \[s\].
    pub duration: f64,
    pub seed: u64,
}

/// Tolerances of the verdict: V may rise by this relative amount per step (rounding of the log's
/// rotation vector and of the chart map), and the run must end with V(T) ≤ this × V(0)
/// e^{−λT}-independent floor (see [`FlightReport::failures`]).
pub const STEP_TOLERANCE: f64 = 1e-9;

impl FlightReport {
    /// Every violated expectation, in words (empty = the test passes): a start that diverged, V that
    /// rose at a step, or V(T) > V(0) e^{−λT} (the certified rate) by more than 1 %.
    pub fn failures(&self) -> Vec<String> {
        let mut out = Vec::new();
        for (i, f) in self.flights.iter().enumerate() {
            if f.diverged {
                out.push(format!("start {i} ({:?}) diverged", f.kind));
            }
            if f.largest_step_ratio > 1.0 + STEP_TOLERANCE {
                out.push(format!(
                    "start {i} ({:?}, V(0) = {:.6} c): V rose at a step by a factor {:.3e}",
                    f.kind, f.v0_over_c, f.largest_step_ratio
                ));
            }
            if f.largest_rate_ratio > 1.01 {
                out.push(format!(
                    "start {i} ({:?}): V exceeded V(0) e^(−λt) by a factor {:.4}",
                    f.kind, f.largest_rate_ratio
                ));
            }
        }
        out
    }
}

/// The whitened start `index` of the seeded sequence: a uniform direction, scaled to the boundary
/// (index ≡ 0 mod 3), to V/c ∈ [0.98, 1) (≡ 1) or uniformly in the ball (≡ 2).
pub fn start(set: &CertifiedSet, seed: u64, index: usize) -> (StartKind, SVector<f64, 12>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index as u64);
    let dir = loop {
        let g = SVector::<f64, 12>::from_fn(|_, _| {
            // A Gaussian by Box–Muller (uniform direction after normalisation).
            let (u1, u2): (f64, f64) = (rng.random_range(1e-300..1.0), rng.random_range(0.0..1.0));
            (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
        });
        if g.norm() > 1e-6 {
            break g.normalize();
        }
    };
    let (kind, frac) = match index % 3 {
        0 => (StartKind::Boundary, 1.0),
        1 => (StartKind::NearBoundary, rng.random_range(0.98f64..1.0)),
        _ => (
            StartKind::Interior,
            rng.random_range(0.0f64..1.0).powf(1.0 / 12.0).powi(2),
        ),
    };
    (kind, set.x_of_y(&(dir * (frac * set.c).sqrt())))
}

/// Flies `n` seeded starts of `set` with `sim` (which must fly the certificate's loop:
/// [`CertifiedSet::matches`]), each for `sim`'s scenario duration, in parallel (deterministic).
pub fn fly(
    sim: &Simulator,
    set: &CertifiedSet,
    n: usize,
    seed: u64,
) -> Result<FlightReport, String> {
    set.matches(sim)?;
    let flights = (0..n)
        .into_par_iter()
        .map(|i| {
            let (kind, x0) = start(set, seed, i);
            fly_one(sim, set, kind, &x0)
        })
        .collect();
    Ok(FlightReport {
        flights,
        duration: sim.scenario.duration,
        seed,
    })
}

/// One start: V at every logged step (the control instants; the thesis scenarios take one
/// integrator step per control period).
pub fn fly_one(
    sim: &Simulator,
    set: &CertifiedSet,
    kind: StartKind,
    x0: &SVector<f64, 12>,
) -> Flight {
    let v0 = set.v(x0);
    let (mut prev, mut step_ratio, mut rate_ratio, mut last, mut steps) =
        (v0, 0.0f64, 0.0f64, v0, 0usize);
    let summary = sim.run_from(&set.state_at(x0), |row| {
        let v = set.v(&set.chart_of_row(row));
        if steps > 0 {
            step_ratio = step_ratio.max(v / prev);
        }
        rate_ratio = rate_ratio.max(v / (v0 * (-set.lambda * row.t).exp()));
        prev = v;
        last = v;
        steps += 1;
    });
    Flight {
        kind,
        v0_over_c: v0 / set.c,
        v_final_ratio: last / v0,
        largest_step_ratio: step_ratio,
        largest_rate_ratio: rate_ratio,
        diverged: summary.diverged_at.is_some(),
        steps,
    }
}

/// A hover scenario at the certificate's reference for `platform` ("thesis" or a TOML path), with
/// the certificate's gains, flown for `duration` seconds (the simulator's defaults otherwise: 500 Hz,
/// saturation on, no noise).
pub fn hover_scenario(
    set: &CertifiedSet,
    platform: &str,
    duration: f64,
) -> model::simulation::Scenario {
    let mut sc = model::simulation::Scenario::hover(duration);
    sc.name = "certified_set".into();
    sc.platform = platform.into();
    sc.base_dir = None;
    sc.gains = set.gains;
    sc.reference.position = set.reference.position.into();
    sc.reference.heading = set.reference.heading.into();
    sc
}
