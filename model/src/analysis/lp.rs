//! Small dense linear programs solved with `clarabel` (an interior-point conic solver, pure Rust).
//!
//! The hover conditions (4.2), (4.3), (4.5) and the margin-maximising hover input are linear programs
//! in u. This is the one place that talks to the solver: callers state `maximise cᵀx` subject to
//! equalities `a·x = r` and inequalities `a·x ≥ r`, and get back a status they must handle.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
    SupportedConeT, ZeroConeT,
};

/// A linear program `maximise cᵀx s.t. E x = e, G x ≥ g` in dense form.
#[derive(Clone, Debug, Default)]
pub struct LinearProgram {
    /// c, one entry per variable.
    pub objective: Vec<f64>,
    /// Rows of E with their right-hand sides.
    pub equalities: Vec<(Vec<f64>, f64)>,
    /// Rows of G with their right-hand sides (row · x ≥ rhs).
    pub inequalities: Vec<(Vec<f64>, f64)>,
}

/// What the solver concluded.
#[derive(Clone, Debug, PartialEq)]
pub enum LpOutcome {
    /// An optimal point and the optimal value cᵀx.
    Optimal { x: Vec<f64>, value: f64 },
    /// No x satisfies the constraints (the solver returned a certificate of primal infeasibility).
    Infeasible,
    /// The objective is unbounded above.
    Unbounded,
    /// The solver stopped without a verdict (iteration limit, numerical trouble); the status says why.
    Failed(String),
}

impl LpOutcome {
    /// The optimal value, if there is one.
    pub fn value(&self) -> Option<f64> {
        match self {
            LpOutcome::Optimal { value, .. } => Some(*value),
            _ => None,
        }
    }
}

impl LinearProgram {
    /// A program in `n` variables with a zero objective.
    pub fn new(n: usize) -> Self {
        LinearProgram {
            objective: vec![0.0; n],
            ..Default::default()
        }
    }

    /// (4.3): the program over (u, t) ∈ ℝⁿ⁺¹: maximise t s.t. every `row · u = 0`, Σ u = 1, u_i ≥ t.
    /// Its optimum is positive iff the subspace the rows annihilate holds a strictly positive u.
    pub fn largest_smallest_entry(n: usize, rows: impl IntoIterator<Item = Vec<f64>>) -> Self {
        let mut lp = LinearProgram::new(n + 1);
        lp.objective[n] = 1.0;
        for mut row in rows {
            row.push(0.0);
            lp.equal(row, 0.0);
        }
        let mut sum = vec![1.0; n];
        sum.push(0.0);
        lp.equal(sum, 1.0);
        for i in 0..n {
            let mut row = vec![0.0; n + 1];
            row[i] = 1.0;
            row[n] = -1.0;
            lp.at_least(row, 0.0);
        }
        lp
    }

    /// Adds `row · x = rhs`.
    pub fn equal(&mut self, row: Vec<f64>, rhs: f64) -> &mut Self {
        debug_assert_eq!(row.len(), self.objective.len());
        self.equalities.push((row, rhs));
        self
    }

    /// Adds `row · x ≥ rhs`.
    pub fn at_least(&mut self, row: Vec<f64>, rhs: f64) -> &mut Self {
        debug_assert_eq!(row.len(), self.objective.len());
        self.inequalities.push((row, rhs));
        self
    }

    /// Solves it. Clarabel's form is `min ½xᵀPx + qᵀx s.t. Ax + s = b, s ∈ K`: equalities go to the
    /// zero cone and `G x ≥ g` becomes `−G x + s = −g`, s ≥ 0.
    pub fn maximise(&self) -> LpOutcome {
        let n = self.objective.len();
        let p = CscMatrix::<f64>::zeros((n, n));
        let q: Vec<f64> = self.objective.iter().map(|c| -c).collect();
        let mut rows: Vec<Vec<f64>> = Vec::new();
        let mut b = Vec::new();
        for (row, rhs) in &self.equalities {
            rows.push(row.clone());
            b.push(*rhs);
        }
        for (row, rhs) in &self.inequalities {
            rows.push(row.iter().map(|v| -v).collect());
            b.push(-rhs);
        }
        let a = if rows.is_empty() {
            CscMatrix::<f64>::zeros((0, n))
        } else {
            CscMatrix::from(&rows)
        };
        let mut cones: Vec<SupportedConeT<f64>> = Vec::new();
        if !self.equalities.is_empty() {
            cones.push(ZeroConeT(self.equalities.len()));
        }
        if !self.inequalities.is_empty() {
            cones.push(NonnegativeConeT(self.inequalities.len()));
        }
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(500)
            .build()
            .expect("static clarabel settings are valid");
        let mut solver = match DefaultSolver::new(&p, &q, &a, &b, &cones, settings) {
            Ok(s) => s,
            Err(e) => return LpOutcome::Failed(format!("solver setup: {e}")),
        };
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => LpOutcome::Optimal {
                x: sol.x.clone(),
                value: -sol.obj_val,
            },
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
                LpOutcome::Infeasible
            }
            SolverStatus::DualInfeasible | SolverStatus::AlmostDualInfeasible => {
                LpOutcome::Unbounded
            }
            other => LpOutcome::Failed(format!("{other:?}")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_box_lp() {
        // max x + y s.t. x + 2y = 2, x ≥ 0, y ≥ 0 → x = 2, y = 0, value 2.
        let mut lp = LinearProgram::new(2);
        lp.objective = vec![1.0, 1.0];
        lp.equal(vec![1.0, 2.0], 2.0)
            .at_least(vec![1.0, 0.0], 0.0)
            .at_least(vec![0.0, 1.0], 0.0);
        match lp.maximise() {
            LpOutcome::Optimal { x, value } => {
                assert!((value - 2.0).abs() < 1e-7);
                assert!((x[0] - 2.0).abs() < 1e-6 && x[1].abs() < 1e-6);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn reports_infeasible_and_unbounded() {
        let mut lp = LinearProgram::new(1);
        lp.at_least(vec![1.0], 1.0).at_least(vec![-1.0], 0.0);
        assert_eq!(lp.maximise(), LpOutcome::Infeasible);
        let mut lp = LinearProgram::new(1);
        lp.objective = vec![1.0];
        lp.at_least(vec![1.0], 0.0);
        assert_eq!(lp.maximise(), LpOutcome::Unbounded);
    }

    /// The value is the optimum of an LP with a known one (max x s.t. x ≤ 3 → 3), and none without.
    #[test]
    fn the_value_is_the_optimum_and_only_then() {
        let mut lp = LinearProgram::new(1);
        lp.objective = vec![1.0];
        lp.at_least(vec![1.0], 0.0).at_least(vec![-1.0], -3.0);
        let v = lp.maximise().value().unwrap();
        assert!((v - 3.0).abs() < 1e-7, "{v}");
        assert_eq!(LpOutcome::Infeasible.value(), None);
        assert_eq!(LpOutcome::Unbounded.value(), None);
    }
}
