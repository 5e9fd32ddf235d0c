//! The proof chain of Ch. 6 at one point, computed once and shared by every claim that cites it:
//! the V̇1 chain (6.21)–(6.28) (read by (6.28)), the V̇2 chain (6.22)–(6.37) (by (6.37) and (6.40)),
//! App. D (by (D.11) and (6.36)), (6.27) (by (6.27) and (6.36)), the sides of (6.44), (6.54) (by
//! (6.57)) and the right-hand sides (6.28), (6.37), (6.40), (6.43), (6.57) (by (6.40), (6.43),
//! Sec. 6.5). Only the thesis statements' steps live here; a weakened copy changes its headline.
//! The type is declared in the parent module, so the sections that read it do not depend on this
//! module (which depends on them).

use bounds::W2Variant;

use super::omega_d::{step_d11, step_tau, steps_d11};
use super::v_bounds::{v1_sides, v2_sides};
use super::v_rate::v_dot_rhs;
use super::v1_rate::{steps_627, steps_628};
use super::v2_rate::{steps_v2, v2_rhs};
use super::{Chain, Constants};
use crate::point::Point;

impl Chain {
    /// The chain at `p`.
    pub fn new(k: &Constants, p: &Point) -> Self {
        let a = &k.s.analysis;
        let v1_dot_bound = a.v1_dot_bound(p.z1, p.z2, k.c1);
        let rhs_637 = a.v2_dot_bound(p.z1, p.z2, k.c2, W2Variant::Rederived);
        Chain {
            x627: steps_627(k, p),
            v1: steps_628(k, p, v1_dot_bound),
            v2: steps_v2(k, p, rhs_637),
            d11: steps_d11(k, p),
            d11_bound: step_d11(k, p),
            tau: step_tau(k, p),
            v1_sides: v1_sides(k, p, false),
            v2_sides: v2_sides(k, p, false),
            lyapunov: a.lyapunov_bounds(p.z1, p.z2, k.c1, k.c2),
            v1_dot_bound,
            v2_rhs_printed: v2_rhs(k, p, &k.w2_printed, false),
            v2_rhs_rederived: v2_rhs(k, p, &k.w2_rederived, false),
            v_dot_rhs: v_dot_rhs(k, p, false),
        }
    }
}
