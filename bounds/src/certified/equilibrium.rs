//! (2.22) under (5.4)–(5.17) at hover: a proved enclosure of the *exact* equilibrium of the chart
//! closed loop, by the Krawczyk test (issue 14, items 5–6).
//!
//! The chart loop f of `model::chart` (x = (e_p, v, η, ω), R = R_eq cay(η), R_eq the f64 desired
//! attitude at rest) is built from f64 platform data. In exact arithmetic on those data x = 0 is an
//! equilibrium only up to rounding (F2 F2† = I, R_d(0) = R_eq, … hold to ≈ 1e-15), so the point the
//! second-order Lyapunov test must be evaluated at is the zero x* of f, not 0. The Krawczyk operator
//!   K(X) = x̃ − Y f(x̃) + (I − Y [Df(X)]) (X − x̃),
//! with x̃ an f64 Newton estimate, Y ≈ Df(x̃)⁻¹ (any f64 matrix), [f(x̃)] the interval enclosure of
//! the field at x̃ and [Df(X)] the interval-dual enclosure of the Jacobian over the box X, contains
//! g(X) for g(x) = x − Y f(x) (mean-value form; for the saturation's Lipschitz kinks the interval
//! duals enclose Clarke's generalised Jacobian, which the mean-value form needs). If K(X) lies in
//! the interior of X, g maps X into itself (Brouwer: a fixed point, i.e. a zero of f, since
//! K(X) ⊂ int X forces Y to be nonsingular) and the zero is unique in X (Krawczyk 1969, Moore 1977;
//! Neumaier, *Interval Methods for Systems of Equations*, Thm 5.1.8). Every interval evaluation runs
//! through `model::interval::certified`: an undecided comparison voids the test.

use inari::Interval;
use model::chart::{ChartLoop, DIM, IntervalMatrix, chart_field};
use model::interval::{Jet2, certified};
use model::{HoverController, Reference, lift};
use nalgebra::{SMatrix, SVector};
use serde::Serialize;

use super::scalar::{point, span};

/// The outcome of one Krawczyk test on the box x̃ + [−δ, δ]¹².
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KrawczykTest {
    /// x̃ (f64).
    pub centre: Vec<f64>,
    /// δ: the half-width of X in every coordinate.
    pub radius: f64,
    /// K(X) ⊂ int X: the exact equilibrium exists in X and is unique there.
    pub contained: bool,
    /// max_i |K(X)_i − x̃_i| (upper bound): how far from x̃ the zero can be.
    pub image_radius: f64,
    /// sup ‖[f(x̃)]‖_∞: the field's residual at x̃ (rounding of the platform data).
    pub residual: f64,
    /// Upper bound of ‖I − Y [Df(X)]‖_∞ (the contraction; must be < 1 for K(X) ⊂ int X).
    pub contraction: f64,
    /// Why the test could not be evaluated (an interval evaluation was voided), if so.
    pub voided: Option<String>,
}

/// The box x̃ + [−δ, δ] per coordinate, rounded outward.
pub fn box_around(centre: &[f64; DIM], radius: f64) -> [Interval; DIM] {
    std::array::from_fn(|i| point(centre[i]) + span(-radius, radius))
}

fn f64_jacobian(m: &IntervalMatrix) -> SMatrix<f64, 12, 12> {
    ChartLoop::midpoint(m)
}

/// The Krawczyk test of the box x̃ + [−δ, δ]¹² with preconditioner `y`.
pub fn krawczyk(
    chart: &ChartLoop,
    centre: &[f64; DIM],
    radius: f64,
    y: &SMatrix<f64, 12, 12>,
) -> KrawczykTest {
    let mut out = KrawczykTest {
        centre: centre.to_vec(),
        radius,
        contained: false,
        image_radius: f64::INFINITY,
        residual: f64::INFINITY,
        contraction: f64::INFINITY,
        voided: None,
    };
    let x = box_around(centre, radius);
    let at = centre.map(point);
    let (fx, dfx) = match (chart.field_enclosure(&at), chart.jacobian_enclosure(&x)) {
        (Ok(f), Ok((_, j))) => (f, j),
        (Err(e), _) | (_, Err(e)) => {
            out.voided = Some(format!("{e:?}"));
            return out;
        }
    };
    out.residual = fx.iter().fold(0.0f64, |a, v| a.max(v.mag()));
    let zero = point(0.0);
    let mut image_radius = 0.0f64;
    let mut contraction = 0.0f64;
    let mut contained = true;
    for i in 0..DIM {
        let yf = (0..DIM).fold(zero, |s, k| s + point(y[(i, k)]) * fx[k]);
        let mut row_sum = 0.0f64;
        let mut k_i = at[i] - yf;
        for j in 0..DIM {
            let ydf = (0..DIM).fold(zero, |s, k| s + point(y[(i, k)]) * dfx[k][j]);
            let c = point(if i == j { 1.0 } else { 0.0 }) - ydf;
            row_sum += c.mag();
            k_i += c * (x[j] - at[j]);
        }
        let ok =
            !k_i.is_empty() && k_i.inf().is_finite() && k_i.sup().is_finite() && k_i.interior(x[i]);
        contained &= ok;
        image_radius = image_radius.max((k_i - at[i]).mag());
        contraction = contraction.max(row_sum);
    }
    out.contained = contained;
    out.image_radius = image_radius;
    out.contraction = contraction;
    out
}

/// The proved enclosure of the exact equilibrium: the first passing Krawczyk box.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EquilibriumBox {
    /// The passing test (centre x̃, δ, the image, the contraction, the residual).
    pub test: KrawczykTest,
    /// The box X itself (inf, sup per coordinate; an outward rounding of x̃ ± δ).
    pub lower: Vec<f64>,
    pub upper: Vec<f64>,
    /// ‖x̃‖_∞: how far from the chart origin x = 0 the f64 estimate is.
    pub centre_offset: f64,
    /// The chart field is C² on X: one evaluation of the model's closed loop on [`Jet2`] over X
    /// ran with every comparison decided and every kink (rotor saturation's clamp, abs, min, max)
    /// and √'s 0 strictly away from X, so one smooth branch of the code is f on all of X — what the
    /// second-order expansion of V̇ at x* needs (the Krawczyk test itself needs only Lipschitz).
    pub smooth: bool,
    /// sup |R_eqᵀR_eq − I| over the entries (interval): R_eq is the f64 matrix, so the chart loop is
    /// the model's dynamics on R_eq·SO(3) (invariant under Ṙ = R S(ω)), which is SO(3) only up
    /// to this defect.
    pub r_eq_orthogonality_defect: f64,
    /// The preconditioner Y (f64, row-major): the negative controls reuse it.
    #[serde(skip)]
    pub preconditioner: SMatrix<f64, 12, 12>,
}

impl EquilibriumBox {
    /// X as intervals.
    pub fn intervals(&self) -> [Interval; DIM] {
        std::array::from_fn(|i| span(self.lower[i], self.upper[i]))
    }
}

/// True if the chart field runs on [`Jet2`] over the box `b` with no voiding event (see
/// [`EquilibriumBox::smooth`]).
pub fn smooth_on(chart: &ChartLoop, b: &[Interval; DIM]) -> bool {
    let c: HoverController<Jet2> = chart.controller.cast();
    let r: Reference<Jet2> = chart.reference.cast();
    let q = chart.r_eq.map(lift::<Jet2>);
    let x = SVector::<Jet2, 12>::from_fn(|i, _| Jet2::seed(b[i], point(1.0)));
    certified(|| chart_field(&c, &r, &q, &x)).is_ok_and(|f| f.iter().all(Jet2::is_bounded))
}

/// sup over the entries of |MᵀM − I|, in interval arithmetic.
pub fn orthogonality_defect(m: &nalgebra::Matrix3<f64>) -> f64 {
    let mut d = 0.0f64;
    for i in 0..3 {
        for j in 0..3 {
            let e = (0..3).fold(point(0.0), |a, k| a + point(m[(k, i)]) * point(m[(k, j)]))
                - point(if i == j { 1.0 } else { 0.0 });
            d = d.max(e.mag());
        }
    }
    d
}

/// The radii tried: δ = 4 × (the Newton step's size, floored at 1e-15) × 10^k, k = 0, …, 6.
const RADIUS_STEPS: usize = 7;

/// Encloses the exact zero of the chart field near x = 0: x̃ by two f64 Newton steps from 0, Y the
/// f64 inverse of the midpoint Jacobian at x̃, then the Krawczyk test on x̃ + [−δ, δ]¹² for a
/// growing δ. `None` if no tried box passes (or the Jacobian is singular).
pub fn enclose_equilibrium(chart: &ChartLoop) -> Option<EquilibriumBox> {
    let zero = [point(0.0); DIM];
    let j0 = f64_jacobian(&chart.jacobian_enclosure(&zero).ok()?.1);
    let y0 = j0.try_inverse()?;
    let mut xt = SVector::<f64, 12>::zeros();
    for _ in 0..2 {
        xt -= y0 * chart.field(&xt);
    }
    let centre: [f64; DIM] = std::array::from_fn(|i| xt[i]);
    let jt = f64_jacobian(&chart.jacobian_enclosure(&centre.map(point)).ok()?.1);
    let y = jt.try_inverse()?;
    let step = (y * chart.field(&xt)).amax().max(1e-15);
    (0..RADIUS_STEPS).find_map(|k| {
        let radius = 4.0 * step * 10f64.powi(k as i32);
        let test = krawczyk(chart, &centre, radius, &y);
        test.contained.then(|| {
            let x = box_around(&centre, radius);
            EquilibriumBox {
                test,
                smooth: smooth_on(chart, &x),
                r_eq_orthogonality_defect: orthogonality_defect(&chart.r_eq),
                lower: x.iter().map(|v| v.inf()).collect(),
                upper: x.iter().map(|v| v.sup()).collect(),
                centre_offset: xt.amax(),
                preconditioner: y,
            }
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    fn thesis_chart() -> ChartLoop {
        ChartLoop::new(
            &HoverController::thesis(),
            &Reference::hover_at(Vector3::zeros()),
        )
    }

    /// The thesis platform's equilibrium is enclosed in a box of radius ≤ 1e-12 around an estimate
    /// within 1e-12 of the chart origin, and the f64 field is at rounding level inside it.
    #[test]
    fn the_exact_equilibrium_is_enclosed_in_a_tiny_box() {
        let chart = thesis_chart();
        let eq = enclose_equilibrium(&chart).expect("Krawczyk box");
        eprintln!("{eq:?}");
        assert!(eq.test.contained && eq.test.voided.is_none() && eq.smooth);
        assert!(eq.r_eq_orthogonality_defect < 1e-14);
        assert!(eq.test.radius <= 1e-12, "{:?}", eq.test);
        assert!(eq.test.contraction < 1e-6, "{:?}", eq.test);
        assert!(eq.test.image_radius < eq.test.radius);
        assert!(eq.centre_offset < 1e-12, "{}", eq.centre_offset);
        let x = eq.intervals();
        for i in 0..DIM {
            assert!(x[i].contains(eq.test.centre[i]));
        }
    }

    /// Negative controls: a box too small to hold the rounding of f(x̃) (δ/1000) fails, and so
    /// does a box of the passing radius moved by 3δ (it cannot contain the zero); a preconditioner
    /// that is far from Df⁻¹ (Y = 0) fails for every radius.
    #[test]
    fn wrong_boxes_fail_the_krawczyk_test() {
        let chart = thesis_chart();
        let eq = enclose_equilibrium(&chart).unwrap();
        let y = eq.preconditioner;
        let c: [f64; DIM] = std::array::from_fn(|i| eq.test.centre[i]);
        let r = eq.test.radius;
        assert!(krawczyk(&chart, &c, r, &y).contained);
        assert!(!krawczyk(&chart, &c, r * 1e-3, &y).contained);
        let mut moved = c;
        moved[0] += 3.0 * r;
        assert!(!krawczyk(&chart, &moved, r, &y).contained);
        let mut moved = c;
        moved[7] -= 3.0 * r;
        assert!(!krawczyk(&chart, &moved, r, &y).contained);
        assert!(!krawczyk(&chart, &c, r, &SMatrix::zeros()).contained);
        // The smoothness test flags a box that reaches a kink: a rotor driven to its limit by a
        // large attitude error (a box this wide straddles the clamp or voids some comparison).
        let wide: [Interval; DIM] = std::array::from_fn(|_| span(-0.9, 0.9));
        assert!(!smooth_on(&chart, &wide));
    }

    /// The enclosed zero is where the f64 field vanishes to rounding, and Df over the box contains
    /// the f64 Jacobian at the estimate.
    #[test]
    fn the_box_agrees_with_f64_newton() {
        let chart = thesis_chart();
        let eq = enclose_equilibrium(&chart).unwrap();
        let xt = SVector::<f64, 12>::from_column_slice(&eq.test.centre);
        assert!(chart.field(&xt).amax() < 1e-13, "{}", chart.field(&xt));
        let (_, j) = chart.jacobian_enclosure(&eq.intervals()).unwrap();
        let (_, jt) = chart
            .jacobian_enclosure(&std::array::from_fn(|i| point(xt[i])))
            .unwrap();
        for i in 0..DIM {
            for k in 0..DIM {
                assert!(
                    jt[i][k].subset(j[i][k]),
                    "{i} {k}: {:?} ⊄ {:?}",
                    jt[i][k],
                    j[i][k]
                );
                assert!(j[i][k].wid() < 1e-8, "{:?}", j[i][k]);
            }
        }
    }
}

#[cfg(test)]
mod platforms {
    use super::*;
    use model::{Allocation, Gains, HoverDirection, Platform};
    use nalgebra::Vector3;

    /// The example platforms (`examples/platforms`) under the thesis gains: every hoverable one has a
    /// Krawczyk box of radius < 1e-11 on which the chart field is smooth (printed with --nocapture).
    #[test]
    fn krawczyk_boxes_of_the_example_platforms() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/platforms");
        let mut names: Vec<_> = std::fs::read_dir(dir).unwrap().flatten().collect();
        names.sort_by_key(|e| e.path());
        for e in names {
            let p = Platform::from_file(&e.path()).unwrap();
            let alloc = Allocation::new(&p);
            let Some(hover) = HoverDirection::default_for(&alloc) else {
                println!("{:?}: not hoverable", e.file_name());
                continue;
            };
            let c = HoverController::new(&p, &alloc, &hover, &Gains::THESIS);
            let chart = ChartLoop::new(&c, &Reference::hover_at(Vector3::zeros()));
            match enclose_equilibrium(&chart) {
                Some(b) if b.test.radius < 1e-11 && b.smooth => println!(
                    "{:?}: δ = {:.2e}, ‖x̃‖∞ = {:.2e}, contraction {:.1e}, smooth {}",
                    e.file_name(),
                    b.test.radius,
                    b.centre_offset,
                    b.test.contraction,
                    b.smooth
                ),
                other => panic!(
                    "{:?}: no small smooth Krawczyk box: {other:?}",
                    e.file_name()
                ),
            }
        }
    }
}
