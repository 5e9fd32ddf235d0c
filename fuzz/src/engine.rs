//! The falsification engine: random search over the claim's domain, adversarial local search
//! (Nelder–Mead from `argmin`) from the worst random points, shrinking, and reports.
//!
//! Determinism: the random phase is cut into fixed chunks; chunk c draws from a ChaCha8 stream
//! seeded by (seed, claim, c), and chunk results are reduced in chunk order, so the report depends
//! on the seed and budget only, not on the thread count. A time budget, when given, skips chunks
//! that start late and is then the one source of run-to-run variation (the report says so).

use std::cell::{Cell, RefCell};
use std::io::IsTerminal;
use std::time::Instant;

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::neldermead::NelderMead;
use bounds::AnalysisParams;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use nalgebra::Vector3;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::claims::{CLAIMS, Claim, Constants, known_ids};
use crate::error::FuzzError;
use crate::point::{Assumption, Point};
use crate::report::{
    AssumptionCounts, BudgetSummary, ClaimReport, Counterexample, ModeCounts, Verdict,
};
use crate::sampler::{Domain, ErrorState, Mode, sample};
use crate::setup::Setup;

/// Samples per chunk of the random phase (the unit of parallelism and of seeding).
const CHUNK: usize = 128;
/// Chunks per parallel batch (memory bound: a batch of chunk statistics at a time).
const BATCH: usize = 256;

/// How much work a campaign may do.
#[derive(Clone, Debug, PartialEq)]
pub struct Budget {
    /// Random samples per claim.
    pub samples: usize,
    /// Wall-clock limit per claim for the random phase (non-deterministic when it binds).
    pub seconds: Option<f64>,
    /// Adversarial starts (from the worst random points; as many again among points meeting the premises).
    pub local_starts: usize,
    /// Nelder–Mead iterations per start.
    pub local_iters: u64,
    /// Draw a progress bar on a terminal (never when stderr is not a TTY).
    pub progress: bool,
}

impl Default for Budget {
    /// The default (test) budget: 2000 samples, 3 + 3 adversarial starts of 150 iterations.
    fn default() -> Self {
        Budget {
            samples: 2000,
            seconds: None,
            local_starts: 3,
            local_iters: 150,
            progress: false,
        }
    }
}

impl Budget {
    /// Rejects budgets that cannot run.
    pub fn validate(&self) -> Result<(), FuzzError> {
        if self.samples == 0 {
            return Err(FuzzError::invalid("samples", "must be >= 1", 0.0));
        }
        if let Some(s) = self.seconds
            && !(s.is_finite() && s > 0.0)
        {
            return Err(FuzzError::invalid("seconds", "must be finite and > 0", s));
        }
        Ok(())
    }
}

fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

fn fnv1a(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
    })
}

/// The RNG of chunk `chunk` of claim `id` under `seed`.
pub fn chunk_rng(seed: u64, id: &str, chunk: usize) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(splitmix64(
        seed ^ splitmix64(fnv1a(id) ^ splitmix64(chunk as u64)),
    ))
}

/// The sample mode of the i-th sample: half uniform, a quarter boundary-biased, a quarter
/// conditioned on the App. D premises.
fn mode_of(i: usize) -> Mode {
    match i % 4 {
        0 | 1 => Mode::Uniform,
        2 => Mode::Boundary,
        _ => Mode::Premises,
    }
}

fn premises_met(claim: &Claim, p: &Point, setup: &Setup) -> bool {
    let a = p.assumptions(setup);
    claim.premises.iter().all(|q| q.met(&a))
}

fn broken_premises(claim: &Claim, p: &Point, setup: &Setup) -> Vec<String> {
    let a = p.assumptions(setup);
    claim
        .premises
        .iter()
        .filter(|q| !q.met(&a))
        .map(|q| q.describe().to_string())
        .collect()
}

/// One of `count` disjoint parts of a campaign: the chunks c with c mod count = index. The chunks
/// and their seeds are those of the whole campaign, so N shards together draw exactly the samples one
/// machine draws, and [`RandomPhase::merge`] of their phases (in any order) is the one-machine phase.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// K in `--shard K/N` (0-based).
    pub index: usize,
    /// N in `--shard K/N`.
    pub count: usize,
}

impl Shard {
    /// The whole campaign (one shard).
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parses `K/N` with 0 ≤ K < N.
    pub fn parse(s: &str) -> Result<Shard, String> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| format!("expected K/N (e.g. 0/4), got {s:?}"))?;
        let parse = |t: &str, what: &str| {
            t.trim()
                .parse::<usize>()
                .map_err(|_| format!("{what} in K/N must be a non-negative integer, got {s:?}"))
        };
        let (index, count) = (parse(k, "K")?, parse(n, "N")?);
        if count == 0 || index >= count {
            return Err(format!("must satisfy 0 <= K < N, got {s:?}"));
        }
        Ok(Shard { index, count })
    }

    /// Whether chunk `c` (of [`CHUNK`] samples, in index order) belongs to this shard.
    pub fn owns(&self, c: usize) -> bool {
        c % self.count == self.index
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// A point of the random phase ranked by its violation ratio; ties go to the lower sample index, so
/// the top-k is unique and the same however the samples were split (over threads or shards).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(into = "RankedBits", from = "RankedBits")]
pub struct Ranked {
    pub ratio: f64,
    /// The global sample index (chunk · CHUNK + position).
    pub index: u64,
    pub x: ErrorState,
}

/// [`Ranked`] as IEEE bit patterns: exact through JSON (and NaN-safe) whatever the float parser.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
struct RankedBits {
    ratio_bits: u64,
    index: u64,
    state_bits: [u64; 12],
}

impl From<Ranked> for RankedBits {
    fn from(r: Ranked) -> Self {
        RankedBits {
            ratio_bits: r.ratio.to_bits(),
            index: r.index,
            state_bits: r.x.to_array().map(f64::to_bits),
        }
    }
}

impl From<RankedBits> for Ranked {
    fn from(r: RankedBits) -> Self {
        Ranked {
            ratio: f64::from_bits(r.ratio_bits),
            index: r.index,
            x: ErrorState::from_array(&r.state_bits.map(f64::from_bits)),
        }
    }
}

/// Everything the report takes from the random phase: counts, and the worst points with their
/// indices. Mergeable: counts add, and the top-k of a union is the top-k of the parts' top-k.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RandomPhase {
    pub tried: usize,
    pub modes: ModeCounts,
    pub met: AssumptionCounts,
    pub violations: usize,
    pub violations_under_premises: usize,
    /// The worst points overall and among those meeting the premises, best first.
    pub worst: Vec<Ranked>,
    pub worst_premises: Vec<Ranked>,
}

impl RandomPhase {
    /// Adds the counts of `st` and its worst points (the caller trims with [`keep_top`]).
    pub fn merge(&mut self, st: RandomPhase) {
        self.tried += st.tried;
        self.modes.uniform += st.modes.uniform;
        self.modes.boundary += st.modes.boundary;
        self.modes.premise_conditioned += st.modes.premise_conditioned;
        self.met.heading += st.met.heading;
        self.met.force_min += st.met.force_min;
        self.met.all_premises += st.met.all_premises;
        self.violations += st.violations;
        self.violations_under_premises += st.violations_under_premises;
        self.worst.extend(st.worst);
        self.worst_premises.extend(st.worst_premises);
    }

    /// Keeps the `k` worst of each list.
    pub fn trim(&mut self, k: usize) {
        keep_top(&mut self.worst, k);
        keep_top(&mut self.worst_premises, k);
    }
}

/// The k largest ratios, ties by lower index: a total order, so the result does not depend on the
/// order the points arrived in (the stable sort by ratio of the index-ordered list gives the same).
fn keep_top(v: &mut Vec<Ranked>, k: usize) {
    v.sort_by(|a, b| b.ratio.total_cmp(&a.ratio).then(a.index.cmp(&b.index)));
    v.truncate(k);
}

/// How many worst points a campaign keeps per list.
pub fn keep_of(budget: &Budget) -> usize {
    budget.local_starts.max(1)
}

fn run_chunk(
    claim: &Claim,
    k: &Constants,
    weakened: bool,
    seed: u64,
    chunk: usize,
    n: usize,
    keep: usize,
) -> RandomPhase {
    let setup = k.setup();
    let mut rng = chunk_rng(seed, claim.id, chunk);
    // Room for the trimming threshold below: no allocation per sample.
    let cap = 4 * keep.max(1) + 1;
    let mut st = RandomPhase {
        worst: Vec::with_capacity(cap),
        worst_premises: Vec::with_capacity(cap),
        ..RandomPhase::default()
    };
    for i in 0..n {
        let mode = mode_of(chunk * CHUNK + i);
        let x = sample(setup, claim.domain, mode, &mut rng);
        let p = Point::new(setup, &x);
        // The headline is all the random phase keeps (counts and ratios); the steps are computed
        // for the reported counterexample only.
        let v = claim.headline(k, &p, weakened);
        let a = p.assumptions(setup);
        let prem = claim.premises.iter().all(|q| q.met(&a));
        st.tried += 1;
        match mode {
            Mode::Uniform => st.modes.uniform += 1,
            Mode::Boundary => st.modes.boundary += 1,
            Mode::Premises => st.modes.premise_conditioned += 1,
        }
        st.met.heading += a.heading as usize;
        st.met.force_min += a.force_min as usize;
        st.met.all_premises += prem as usize;
        if v.violated() {
            st.violations += 1;
            st.violations_under_premises += prem as usize;
        }
        let ranked = Ranked {
            ratio: v.ratio(),
            index: (chunk * CHUNK + i) as u64,
            x,
        };
        st.worst.push(ranked);
        if prem {
            st.worst_premises.push(ranked);
        }
        if st.worst.len() > 4 * keep.max(1) {
            st.trim(keep);
        }
    }
    st.trim(keep);
    st.worst.shrink_to_fit();
    st.worst_premises.shrink_to_fit();
    st
}

/// Radii of the four blocks (e_p, v, ξ, ω) of the search parameterisation.
fn radii(setup: &Setup, domain: Domain) -> [f64; 4] {
    let p = setup.analysis.params;
    [p.ep_max, setup.v_max, domain.angle_max(setup), p.omega_max]
}

/// y ∈ ℝ¹² ↦ a state strictly inside the balls: each block b ↦ R tanh(‖b‖) b/‖b‖.
fn squash(y: &[f64], r: &[f64; 4]) -> ErrorState {
    let mut a = [0.0; 12];
    for (k, rk) in r.iter().enumerate() {
        let b = Vector3::new(y[3 * k], y[3 * k + 1], y[3 * k + 2]);
        let n = b.norm();
        let s = if n < 1e-300 { *rk } else { rk * n.tanh() / n };
        for j in 0..3 {
            a[3 * k + j] = b[j] * s;
        }
    }
    ErrorState::from_array(&a)
}

/// Inverse of [`squash`].
fn unsquash(x: &ErrorState, r: &[f64; 4]) -> Vec<f64> {
    let a = x.to_array();
    let mut y = vec![0.0; 12];
    for (k, rk) in r.iter().enumerate() {
        let b = Vector3::new(a[3 * k], a[3 * k + 1], a[3 * k + 2]);
        let n = b.norm();
        let t = (n / rk).min(1.0 - 1e-12);
        let s = if n < 1e-300 { 1.0 / rk } else { t.atanh() / n };
        for j in 0..3 {
            y[3 * k + j] = b[j] * s;
        }
    }
    y
}

/// −(violation ratio) of the claim at squash(y); 2 (worse than any ratio) outside the domain or,
/// in premise mode, where a premise fails.
struct Objective<'a> {
    claim: &'a Claim,
    setup: &'a Setup,
    k: Constants<'a>,
    weakened: bool,
    premise_mode: bool,
    radii: [f64; 4],
    evaluations: Cell<usize>,
    best: RefCell<(f64, ErrorState)>,
}

impl CostFunction for Objective<'_> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, y: &Self::Param) -> Result<f64, ArgminError> {
        self.evaluations.set(self.evaluations.get() + 1);
        let x = squash(y, &self.radii);
        if !self.claim.domain.contains(self.setup, &x) {
            return Ok(2.0);
        }
        let p = Point::new(self.setup, &x);
        if self.premise_mode && !premises_met(self.claim, &p, self.setup) {
            return Ok(2.0);
        }
        let r = self.claim.headline(&self.k, &p, self.weakened).ratio();
        if !r.is_finite() {
            return Ok(2.0);
        }
        let mut best = self.best.borrow_mut();
        if r > best.0 {
            *best = (r, x);
        }
        Ok(-r)
    }
}

/// Nelder–Mead from `x0`; returns the best point seen and the number of evaluations.
fn local_search(
    claim: &Claim,
    setup: &Setup,
    weakened: bool,
    premise_mode: bool,
    x0: &ErrorState,
    ratio0: f64,
    iters: u64,
) -> ((f64, ErrorState), usize) {
    let r = radii(setup, claim.domain);
    let y0 = unsquash(x0, &r);
    let mut simplex = vec![y0.clone()];
    for i in 0..12 {
        let mut y = y0.clone();
        y[i] += if y[i].abs() > 0.1 { 0.1 * y[i] } else { 0.05 };
        simplex.push(y);
    }
    let problem = Objective {
        claim,
        setup,
        k: Constants::new(setup),
        weakened,
        premise_mode,
        radii: r,
        evaluations: Cell::new(0),
        best: RefCell::new((ratio0, *x0)),
    };
    let run = NelderMead::new(simplex)
        .with_sd_tolerance(1e-14)
        .map_err(|e| e.to_string())
        .and_then(|solver| {
            Executor::new(&problem, solver)
                .configure(|s| s.max_iters(iters))
                .run()
                .map(|_| ())
                .map_err(|e| e.to_string())
        });
    // A failed run (e.g. a degenerate simplex) still leaves the best point seen so far.
    let _ = run;
    let best = *problem.best.borrow();
    (best, problem.evaluations.get())
}

impl CostFunction for &Objective<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, y: &Self::Param) -> Result<f64, ArgminError> {
        (**self).cost(y)
    }
}

/// x rounded to `digits` significant digits.
fn round_sig(x: f64, digits: i32) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let p = 10f64.powi(digits - 1 - x.abs().log10().floor() as i32);
    (x * p).round() / p
}

/// Shrinks a violation toward the origin, fewer nonzero components and round numbers, keeping it
/// a violation, inside the domain and (when `keep_premises`) meeting the premises.
fn shrink(
    claim: &Claim,
    setup: &Setup,
    weakened: bool,
    keep_premises: bool,
    x0: ErrorState,
) -> ErrorState {
    let k = Constants::new(setup);
    let ok = |x: &ErrorState| {
        if !claim.domain.contains(setup, x) {
            return false;
        }
        let p = Point::new(setup, x);
        claim.headline(&k, &p, weakened).violated()
            && (!keep_premises || premises_met(claim, &p, setup))
    };
    let radius = radii(setup, claim.domain);
    let mut cur = x0;
    for _round in 0..20 {
        let before = cur;
        let mut try_with = |f: &dyn Fn(&mut [f64; 12])| {
            let mut a = cur.to_array();
            f(&mut a);
            let cand = ErrorState::from_array(&a);
            if cand != cur && ok(&cand) {
                cur = cand;
            }
        };
        for k in 0..4 {
            try_with(&|a| a[3 * k..3 * k + 3].fill(0.0));
        }
        for i in 0..12 {
            try_with(&|a| a[i] = 0.0);
        }
        // Halving stops at 1 % of the block's radius: a counterexample at 1e-6 is no simpler to
        // read than one at 1e-2, and rounding takes over from there.
        for k in 0..4 {
            try_with(&|a| {
                let n = Vector3::new(a[3 * k], a[3 * k + 1], a[3 * k + 2]).norm();
                if n * 0.5 >= 1e-2 * radius[k] {
                    a[3 * k..3 * k + 3].iter_mut().for_each(|x| *x *= 0.5);
                }
            });
        }
        for digits in [1, 2, 3] {
            for i in 0..12 {
                try_with(&|a| a[i] = round_sig(a[i], digits));
            }
        }
        if cur == before {
            break;
        }
    }
    cur
}

/// Runs one claim (or its weakened copy) under `setup`.
pub fn run_claim(
    claim: &Claim,
    setup: &Setup,
    budget: &Budget,
    seed: u64,
    weakened: bool,
) -> Result<ClaimReport, FuzzError> {
    let start = Instant::now();
    let phase = random_phase(claim, setup, budget, seed, weakened, Shard::WHOLE)?;
    finish_claim(claim, setup, budget, seed, weakened, phase, start)
}

/// The random phase of one claim over the chunks of `shard` (all of them for [`Shard::WHOLE`]).
pub fn random_phase(
    claim: &Claim,
    setup: &Setup,
    budget: &Budget,
    seed: u64,
    weakened: bool,
    shard: Shard,
) -> Result<RandomPhase, FuzzError> {
    budget.validate()?;
    let start = Instant::now();
    let chunks = budget.samples.div_ceil(CHUNK);
    let keep = keep_of(budget);
    let k = Constants::new(setup);
    let mine: Vec<usize> = (0..chunks).filter(|&c| shard.owns(c)).collect();
    let bar = if budget.progress && std::io::stderr().is_terminal() {
        ProgressBar::with_draw_target(Some(mine.len() as u64), ProgressDrawTarget::stderr())
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{msg:>40} [{bar:30}] {pos}/{len} chunks")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(claim.id.to_string());
    // Chunks run in parallel a batch at a time and are merged after each batch, so memory stays
    // bounded however many samples are asked for (the soak run of 10⁸ samples); the top-k under the
    // total order of [`keep_top`] does not depend on the thread count or the shard split.
    let mut total = RandomPhase::default();
    for batch in mine.chunks(BATCH) {
        let stats: Vec<Option<RandomPhase>> = batch
            .par_iter()
            .map(|&c| {
                if budget
                    .seconds
                    .is_some_and(|s| start.elapsed().as_secs_f64() > s)
                {
                    return None;
                }
                let n = CHUNK.min(budget.samples - c * CHUNK);
                let st = run_chunk(claim, &k, weakened, seed, c, n, keep);
                bar.inc(1);
                Some(st)
            })
            .collect();
        for st in stats.into_iter().flatten() {
            total.merge(st);
        }
        total.trim(keep);
    }
    bar.finish_and_clear();
    Ok(total)
}

/// The adversarial phase, shrinking and the report of one claim from its (merged) random phase.
pub fn finish_claim(
    claim: &Claim,
    setup: &Setup,
    budget: &Budget,
    seed: u64,
    weakened: bool,
    mut total: RandomPhase,
    start: Instant,
) -> Result<ClaimReport, FuzzError> {
    budget.validate()?;
    total.trim(keep_of(budget));
    // Adversarial phase: from the worst points over the domain, and (for claims with premises)
    // from the worst points meeting them, constrained to keep meeting them.
    let mut starts: Vec<(bool, f64, ErrorState)> = total
        .worst
        .iter()
        .take(budget.local_starts)
        .map(|w| (false, w.ratio, w.x))
        .collect();
    if !claim.premises.is_empty() {
        starts.extend(
            total
                .worst_premises
                .iter()
                .take(budget.local_starts)
                .map(|w| (true, w.ratio, w.x)),
        );
    }
    let local: Vec<(bool, (f64, ErrorState), usize)> = starts
        .par_iter()
        .map(|&(pm, r, x)| {
            let (best, n) = local_search(claim, setup, weakened, pm, &x, r, budget.local_iters);
            (pm, best, n)
        })
        .collect();
    let adversarial_evaluations = local.iter().map(|l| l.2).sum();

    // Candidates in a fixed order: random worst, then adversarial results.
    let mut cands: Vec<(f64, ErrorState, &str)> = Vec::new();
    cands.extend(total.worst.iter().map(|w| (w.ratio, w.x, "random")));
    cands.extend(
        total
            .worst_premises
            .iter()
            .map(|w| (w.ratio, w.x, "random")),
    );
    cands.extend(local.iter().map(|&(_, (r, x), _)| (r, x, "adversarial")));
    let k = Constants::new(setup);
    let evaluated: Vec<(f64, ErrorState, &str, bool, bool)> = cands
        .iter()
        .map(|&(r, x, by)| {
            let p = Point::new(setup, &x);
            let v = claim.headline(&k, &p, weakened);
            (r, x, by, v.violated(), premises_met(claim, &p, setup))
        })
        .collect();
    let worst_ratio = evaluated
        .iter()
        .map(|e| e.0)
        .fold(f64::NEG_INFINITY, f64::max);
    let worst_under = evaluated
        .iter()
        .filter(|e| e.4)
        .map(|e| e.0)
        .fold(None, |m: Option<f64>, r| Some(m.map_or(r, |m| m.max(r))));
    let pick = |under: bool| {
        evaluated.iter().filter(|e| e.3 && (!under || e.4)).fold(
            None,
            |best: Option<&(f64, ErrorState, &str, bool, bool)>, e| match best {
                Some(b) if b.0 >= e.0 => Some(b),
                _ => Some(e),
            },
        )
    };
    let chosen = pick(true)
        .map(|e| (e, true))
        .or_else(|| pick(false).map(|e| (e, false)));

    let counterexample = chosen.map(|(&(r, x, by, _, _), under)| {
        let shrunk = shrink(claim, setup, weakened, under, x);
        let p = Point::new(setup, &shrunk);
        let v = claim.evaluate(setup, &p, weakened);
        let mut cx = Counterexample::build(setup, &p, &v, broken_premises(claim, &p, setup), by, r);
        // Reproduce from the printed values.
        cx.reproduces = serde_json::to_string(&cx.error_state)
            .ok()
            .and_then(|s| serde_json::from_str::<ErrorState>(&s).ok())
            .map(|back| {
                let q = Point::new(setup, &back);
                let w = claim.headline(&k, &q, weakened);
                w.violated() && w.lhs == v.lhs && w.rhs == v.rhs
            })
            .unwrap_or(false);
        cx
    });
    let verdict = match &counterexample {
        None => Verdict::HoldsOnSamples {
            samples: total.tried,
            adversarial_evaluations,
            sampler: claim.domain.describe().to_string(),
            samples_meeting_premises: total.met.all_premises,
        },
        Some(cx) => Verdict::Violated {
            under_premises: cx.broken_premises.is_empty(),
            broken_premises: cx.broken_premises.clone(),
            first_failing_step: cx.first_failing_step.clone(),
        },
    };
    Ok(ClaimReport {
        claim: claim.id.into(),
        statement: claim.statement.into(),
        weakened,
        weakening: weakened.then(|| claim.weakening.to_string()),
        sampler: claim.domain.describe().into(),
        premises: claim
            .premises
            .iter()
            .map(|q: &Assumption| q.describe().to_string())
            .collect(),
        setup: setup.summary(),
        budget: BudgetSummary {
            samples: budget.samples,
            local_starts: budget.local_starts,
            local_iters: budget.local_iters,
            seed,
            seconds: budget.seconds,
        },
        samples_tried: total.tried,
        modes: total.modes,
        assumptions_met: total.met,
        violations: total.violations,
        violations_under_premises: total.violations_under_premises,
        adversarial_evaluations,
        worst_ratio,
        worst_ratio_under_premises: worst_under,
        counterexample,
        verdict,
        elapsed_seconds: Some(start.elapsed().as_secs_f64()),
    })
}

/// The entry point of the audit registry: the verdict-ready report of claim `id`.
pub fn check_claim(
    id: &str,
    setup: &Setup,
    budget: &Budget,
    seed: u64,
) -> Result<ClaimReport, FuzzError> {
    let claim =
        crate::claims::claim(id).ok_or_else(|| FuzzError::UnknownClaim(id.into(), known_ids()))?;
    run_claim(claim, setup, budget, seed, false)
}

/// [`check_claim`] on the thesis platform and gains with the given analysis parameters.
pub fn check_claim_with_params(
    id: &str,
    params: AnalysisParams,
    budget: &Budget,
    seed: u64,
) -> Result<ClaimReport, FuzzError> {
    let setup = Setup::thesis()?.with_params(params, crate::setup::DEFAULT_V_MAX)?;
    check_claim(id, &setup, budget, seed)
}

/// Every claim, in thesis order.
pub fn run_all(setup: &Setup, budget: &Budget, seed: u64) -> Result<Vec<ClaimReport>, FuzzError> {
    CLAIMS
        .iter()
        .map(|c| run_claim(c, setup, budget, seed, false))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The K/N shards partition the chunks: each chunk belongs to exactly one of them.
    #[test]
    fn the_shards_partition_the_chunks() {
        for n in 1..5 {
            let shards: Vec<Shard> = (0..n)
                .map(|k| Shard::parse(&format!("{k}/{n}")).unwrap())
                .collect();
            for c in 0..20 {
                let owners = shards.iter().filter(|s| s.owns(c)).count();
                assert_eq!(owners, 1, "chunk {c} of {n} shards has {owners} owners");
            }
        }
    }

    /// A budget with a finite positive time limit is accepted; a zero, negative or NaN one is not.
    #[test]
    fn a_budget_with_a_valid_time_limit_is_accepted() {
        let with = |s: f64| Budget {
            seconds: Some(s),
            ..Budget::default()
        };
        assert!(with(1.5).validate().is_ok());
        assert!(Budget::default().validate().is_ok());
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(with(bad).validate().is_err(), "{bad}");
        }
    }

    /// unsquash inverts squash, and stays finite where tanh rounds to 1 (a far-out y maps to the
    /// region's rim, whose preimage is clamped just inside it).
    #[test]
    fn unsquash_inverts_squash_and_stays_finite_at_the_rim() {
        let r = [0.5, 2.0, 0.9, 3.0];
        let y: Vec<f64> = (0..12).map(|i| 0.1 * i as f64 - 0.5).collect();
        let back = unsquash(&squash(&y, &r), &r);
        for i in 0..12 {
            assert!(
                (back[i] - y[i]).abs() < 1e-9,
                "{i}: {} vs {}",
                back[i],
                y[i]
            );
        }
        let far: Vec<f64> = (0..12).map(|i| 40.0 + i as f64).collect();
        let back = unsquash(&squash(&far, &r), &r);
        assert!(back.iter().all(|v| v.is_finite()), "{back:?}");
        // A zero block (the origin of e_p, v, ξ or ω: where shrinking leads) maps to zero, not NaN.
        let mut a = squash(&y, &r).to_array();
        a[9..12].fill(0.0);
        let back = unsquash(&ErrorState::from_array(&a), &r);
        assert_eq!(&back[9..12], &[0.0; 3]);
        assert!(back.iter().all(|v| v.is_finite()), "{back:?}");
    }

    /// A time limit that does not bind changes nothing: with a limit of 10⁶ s the random phase is
    /// the unlimited one, every chunk run.
    #[test]
    fn a_time_limit_that_does_not_bind_changes_nothing() {
        let setup = Setup::thesis().unwrap();
        let c = crate::claims::claim("(6.40)").unwrap();
        let budget = Budget {
            samples: 3 * CHUNK,
            ..Budget::default()
        };
        let limited = Budget {
            seconds: Some(1e6),
            ..budget.clone()
        };
        let free = random_phase(c, &setup, &budget, 3, false, Shard::WHOLE).unwrap();
        let capped = random_phase(c, &setup, &limited, 3, false, Shard::WHOLE).unwrap();
        assert_eq!(capped.tried, 3 * CHUNK);
        assert_eq!(capped, free);
    }

    /// The random phase reports as its worst points those an independent loop over the same samples
    /// finds: chunk c of 128 draws from `chunk_rng(seed, id, c)`, sample i of the campaign (global
    /// index c·128 + i) in the mode uniform, uniform, boundary, premise-conditioned by i mod 4; each
    /// ranked by its headline's violation ratio, ties to the lower index; the k worst overall and
    /// among the samples meeting the premises, with their indices and states. A weakened (6.36)
    /// (App. D's premises; violated) and (6.40), on 3 chunks and a part of a fourth, and (6.40) on
    /// shard 128/129 of 129 chunks: chunk 128 alone (global indices from 16,384), drawn as the whole
    /// campaign draws it.
    #[test]
    fn the_random_phase_reports_the_worst_samples_an_independent_loop_finds() {
        let setup = Setup::thesis().unwrap();
        let k = Constants::new(&setup);
        let budget = |samples: usize| Budget {
            samples,
            local_starts: 2,
            ..Budget::default()
        };
        let far = Shard {
            index: 128,
            count: 129,
        };
        let top = |mut v: Vec<(f64, u64, ErrorState)>| {
            v.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            v.truncate(2);
            v
        };
        let as_tuples = |v: &[Ranked]| {
            v.iter()
                .map(|r| (r.ratio, r.index, r.x))
                .collect::<Vec<_>>()
        };
        let cases = [
            ("(6.36)", true, 3 * CHUNK + 17, Shard::WHOLE),
            ("(6.40)", false, 3 * CHUNK + 17, Shard::WHOLE),
            ("(6.40)", false, 129 * CHUNK, far),
        ];
        for (id, weakened, samples, shard) in cases {
            let c = crate::claims::claim(id).unwrap();
            let phase = random_phase(c, &setup, &budget(samples), 9, weakened, shard).unwrap();
            let (mut all, mut met, mut violations) = (Vec::new(), Vec::new(), 0);
            for chunk in (0..samples.div_ceil(CHUNK)).filter(|&c| shard.owns(c)) {
                let mut rng = chunk_rng(9, c.id, chunk);
                for i in chunk * CHUNK..samples.min((chunk + 1) * CHUNK) {
                    let mode =
                        [Mode::Uniform, Mode::Uniform, Mode::Boundary, Mode::Premises][i % 4];
                    let x = sample(&setup, c.domain, mode, &mut rng);
                    let p = Point::new(&setup, &x);
                    let h = c.headline(&k, &p, weakened);
                    let a = p.assumptions(&setup);
                    all.push((h.ratio(), i as u64, x));
                    if c.premises.iter().all(|q| q.met(&a)) {
                        met.push((h.ratio(), i as u64, x));
                    }
                    violations += h.violated() as usize;
                }
            }
            assert_eq!(phase.tried, all.len());
            assert_eq!(phase.violations, violations, "{id}");
            assert_eq!(phase.met.all_premises, met.len(), "{id}");
            assert_eq!(as_tuples(&phase.worst), top(all), "{id}");
            assert_eq!(as_tuples(&phase.worst_premises), top(met), "{id}");
            assert!(
                weakened == (violations > 0),
                "{id}: {violations} violations"
            );
        }
    }
}
