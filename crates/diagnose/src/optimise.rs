//! The optimiser under every fit: a least-squares problem over a box of parameters, minimised
//! by a coarse scan of the box (which includes the neutral point) and then Levenberg–Marquardt
//! in box-normalised coordinates with forward differences of 1 % of the box (a chord, kept
//! until a step has moved the point by more than its width). The cost of a
//! simulated model is not smooth (stiction and dead bands switch), hence the scan first and
//! the wide difference step. The Jacobian returned at the optimum, which the intervals and
//! the linearised hold-outs read, is the problem's exact one where it has one: there a slope
//! is wanted, not a chord. (Levenberg–Marquardt on exact Jacobians was measured: the same
//! verdicts and values on the benchmark's sets, at 1.5 times the simulations — a direction of
//! the engine's sensitivities costs about what a run does.) It stops once a step buys less than
//! the residuals can tell ([`RESOLVED`]); where a residual jumps, a fit from a scan is then
//! followed by central chords (`central.rs`). Nothing here knows of models or recordings: `fit.rs`
//! poses a model as a [`LeastSquares`] problem, and the tests pose analytic ones.

mod central;

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra::{DMatrix, DVector, Dyn, Owned};
use rayon::prelude::*;

/// A least-squares problem over a box: what the optimiser sees.
pub trait LeastSquares: Sync {
    /// Each parameter's (lo, hi), physical units; lo < hi.
    fn bounds(&self) -> Vec<(f64, f64)>;
    /// The residual vector at `values` (physical units, inside the box), or `None` where the
    /// problem cannot be evaluated (the optimiser steps back from there).
    fn residuals(&self, values: &[f64]) -> Option<DVector<f64>>;
    /// How many of the leading parameters the coarse scan grids (the rest stay at their start):
    /// a hypothesis's own, not the calibration it is fitted jointly with, which the scan would
    /// only throw off its calibrated values. All of them unless said.
    fn scanned(&self) -> usize {
        self.bounds().len()
    }
    /// Whether some residual jumps from one sample to the next (a relay's output, a
    /// thermostat's state recorded), so that it flips at a sample as a switching instant
    /// crosses it and a forward chord may read no slope ([`minimise_from_scan`]). No, unless
    /// said.
    fn jumps(&self) -> bool {
        false
    }
    /// The Jacobian of the residuals at `values` (physical units, one column per parameter)
    /// when the problem has it exactly; `None` (the default): the optimiser takes differences.
    fn jacobian(&self, _values: &[f64]) -> Option<DMatrix<f64>> {
        None
    }
    /// The sum of squares at `values`, or — once it is known to exceed `bound` — a lower bound
    /// of it that does: a problem whose residuals come in parts (a recording set's runs) may
    /// stop evaluating there. The scan asks, for a point that cannot be its best. The default
    /// evaluates everything.
    fn cost_above(&self, values: &[f64], _bound: f64) -> Option<f64> {
        self.residuals(values).map(|r| r.norm_squared())
    }
}

/// Where the optimiser stopped: the values (physical units) and the Jacobian of the residuals
/// there in physical units (`None` when a column could not be evaluated).
#[derive(Debug, Clone)]
pub struct Optimum {
    pub values: Vec<f64>,
    pub jacobian: Option<DMatrix<f64>>,
}

/// The finite-difference step in box coordinates: large enough to see past stick–slip.
const STEP: f64 = 0.01;

/// A step that changes the sum of squares by less than this share of one residual's mean
/// square buys nothing the residuals can tell: Δχ² = 0.01, with σ² estimated from the residuals
/// themselves as the intervals estimate it, so the optimum lies within a tenth of a standard
/// error of where the step lands.
const RESOLVED: f64 = 0.01;

/// The `ftol` of Levenberg–Marquardt for `m` residuals: it stops once a step's predicted and
/// actual reductions of the sum of squares are both at most [`RESOLVED`] · SSE/m — not at the
/// default 30 ε, which it never reaches on a simulated cost (its last steps move a parameter by
/// 10⁻⁷ of its box and run out of patience).
fn resolution(m: usize) -> f64 {
    (RESOLVED / m.max(1) as f64).max(30.0 * f64::EPSILON)
}

/// The problem in box coordinates, as Levenberg–Marquardt takes it: each parameter in [0, 1].
struct Boxed<'a, P: LeastSquares> {
    problem: &'a P,
    bounds: Vec<(f64, f64)>,
    u: DVector<f64>,
    r: Option<DVector<f64>>,
    /// The last chord Jacobian of Levenberg–Marquardt's steps and the point it was taken at.
    chord: std::sync::Mutex<Option<(DVector<f64>, DMatrix<f64>)>>,
}

impl<P: LeastSquares> Boxed<'_, P> {
    fn values(&self, u: &DVector<f64>) -> Vec<f64> {
        self.bounds.iter().zip(u.iter()).map(|((lo, hi), u)| lo + u.clamp(0.0, 1.0) * (hi - lo)).collect()
    }

    fn to_u(&self, v: &[f64]) -> DVector<f64> {
        DVector::from_iterator(
            v.len(),
            self.bounds.iter().zip(v).map(|((lo, hi), v)| ((v - lo) / (hi - lo)).clamp(0.0, 1.0)),
        )
    }

    fn eval(&self, u: &DVector<f64>) -> Option<DVector<f64>> {
        self.problem.residuals(&self.values(u))
    }

    /// The Jacobian at `u` in box coordinates: `exact`, the problem's own where it has one,
    /// else (and for every step of Levenberg–Marquardt) forward differences of 1 % of the box.
    fn jacobian_at(&self, u: &DVector<f64>, r0: &DVector<f64>, exact: bool) -> Option<DMatrix<f64>> {
        let own = || self.problem.jacobian(&self.values(u)).filter(|j| j.shape() == (r0.len(), u.len()));
        if let Some(mut j) = exact.then(own).flatten() {
            // ∂r/∂u = ∂r/∂p · (hi − lo).
            for (c, (lo, hi)) in self.bounds.iter().enumerate() {
                j.column_mut(c).scale_mut(hi - lo);
            }
            return Some(j);
        }
        let n = u.len();
        let cols: Vec<Option<DVector<f64>>> = (0..n)
            .into_par_iter()
            .map(|j| {
                let mut v = u.clone();
                let h = if v[j] + STEP <= 1.0 { STEP } else { -STEP };
                v[j] += h;
                self.eval(&v).map(|r| (r - r0) / h)
            })
            .collect();
        let mut jac = DMatrix::zeros(r0.len(), n);
        for (j, c) in cols.into_iter().enumerate() {
            jac.set_column(j, &c?);
        }
        Some(jac)
    }

    /// The best point of a coarse grid over the box, the neutral point among them (9 points a
    /// side for one parameter — a parameter that moves a resonance makes the misfit wave, and 5
    /// points miss its valley —, 5 for two, 3 for more, at most 81 in all; beyond four
    /// parameters the rest stay neutral), and `also` when given. A grid point is evaluated only
    /// until its cost is known to exceed the best of the points evaluated before it
    /// ([`LeastSquares::cost_above`]), which cannot make it the best: the point found is the
    /// one a whole evaluation of every point finds.
    fn scan(&self, neutral: &DVector<f64>, also: Option<DVector<f64>>) -> DVector<f64> {
        let n = self.problem.scanned().min(neutral.len());
        let side: usize = match n {
            1 => 9,
            2 => 5,
            _ => 3,
        };
        let count = side.pow(n.min(4) as u32);
        let mut grid: Vec<DVector<f64>> = (0..count)
            .map(|i| {
                DVector::from_iterator(
                    neutral.len(),
                    (0..neutral.len()).map(|j| {
                        if j < n.min(4) {
                            ((i / side.pow(j as u32)) % side) as f64 / (side - 1) as f64
                        } else {
                            neutral[j]
                        }
                    }),
                )
            })
            .collect();
        let cost = |r: Option<DVector<f64>>| r.map_or(f64::INFINITY, |r| r.norm_squared());
        let known: Vec<DVector<f64>> = std::iter::once(neutral.clone()).chain(also).collect();
        let first: Vec<f64> = known.par_iter().map(|u| cost(self.eval(u))).collect();
        let near = &known[first.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map_or(0, |(i, _)| i)];
        let mut costs = self.bounded(&grid, near, first.iter().copied().fold(f64::INFINITY, f64::min));
        grid.extend(known);
        costs.extend(first);
        let best = costs.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).map_or(0, |(i, _)| i);
        grid.swap_remove(best)
    }

    /// The costs of `grid`'s points, each evaluated only until it is known to exceed the best
    /// found before it, `best` to begin with. In waves: the points by their distance from
    /// `near` (the valley is likely there), 2, 4, 8… at a time — a wave runs in parallel, and a
    /// good point found early bounds more of the rest. The bounds are the same however many
    /// threads ran, and so are the costs and the count.
    fn bounded(&self, grid: &[DVector<f64>], near: &DVector<f64>, mut best: f64) -> Vec<f64> {
        let mut order: Vec<usize> = (0..grid.len()).collect();
        order.sort_by(|&a, &b| (&grid[a] - near).norm_squared().total_cmp(&(&grid[b] - near).norm_squared()));
        let mut costs = vec![f64::INFINITY; grid.len()];
        let (mut rest, mut size) = (&order[..], 2);
        while !rest.is_empty() {
            let (wave, after) = rest.split_at(size.min(rest.len()));
            (rest, size) = (after, size * 2);
            // Stopped a hair above the bound: a floor summed in another order than the whole
            // cost may differ from it in its last bits.
            let bound = best * (1.0 + 1e-9);
            let found: Vec<f64> = wave
                .par_iter()
                .map(|&i| self.problem.cost_above(&self.values(&grid[i]), bound).unwrap_or(f64::INFINITY))
                .collect();
            for (&i, c) in wave.iter().zip(found) {
                costs[i] = c;
                best = best.min(c);
            }
        }
        costs
    }
}

impl<P: LeastSquares> LeastSquaresProblem<f64, Dyn, Dyn> for Boxed<'_, P> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, u: &DVector<f64>) {
        self.u = u.map(|x| x.clamp(0.0, 1.0));
        self.r = self.eval(&self.u.clone());
    }

    fn params(&self) -> DVector<f64> {
        self.u.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        self.r.clone()
    }

    /// The chord Jacobian at the step's point: the last one again while the point lies within
    /// a chord's width ([`STEP`]) of where it was taken — a chord there reads the same slope to
    /// the curvature over that width, as a new one would, and costs a simulation a parameter.
    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let mut chord = self.chord.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((_, j)) = chord.as_ref().filter(|(at, _)| (&self.u - at).amax() < STEP) {
            return Some(j.clone());
        }
        let j = self.jacobian_at(&self.u, self.r.as_ref()?, false)?;
        *chord = Some((self.u.clone(), j.clone()));
        Some(j)
    }
}

fn boxed<P: LeastSquares>(problem: &P) -> Boxed<'_, P> {
    let bounds = problem.bounds();
    Boxed { problem, u: DVector::zeros(bounds.len()), bounds, r: None, chord: Default::default() }
}

/// The minimum of `problem`: from `start` (physical units), or from the best point of a scan
/// of the box (`neutral` among its points) when `None`; `patience` bounds Levenberg–Marquardt's
/// evaluations (about that many per parameter). `None` when the start cannot be evaluated.
pub fn minimise<P: LeastSquares>(
    problem: &P,
    neutral: &[f64],
    start: Option<&[f64]>,
    patience: usize,
) -> Option<Optimum> {
    descend(problem, neutral, start, patience).map(Descent::optimum)
}

/// Where Levenberg–Marquardt stopped, before the Jacobian there is taken: a fit whose values
/// alone are read (a held-out fold), or one of several starts, need not take it.
pub struct Descent<'a, P: LeastSquares>(Boxed<'a, P>);

impl<P: LeastSquares> Descent<'_, P> {
    /// The values, physical units: [`minimise`]'s to the bit.
    pub fn values(&self) -> Vec<f64> {
        self.0.values(&self.0.u)
    }

    /// The values and the Jacobian of the residuals there, physical units.
    pub fn optimum(self) -> Optimum {
        let b = self.0;
        // Back to physical units: ∂r/∂p = ∂r/∂u / (hi − lo).
        let jacobian = b.r.as_ref().and_then(|r| b.jacobian_at(&b.u, r, true)).map(|mut j| {
            for (c, (lo, hi)) in b.bounds.iter().enumerate() {
                j.column_mut(c).scale_mut(1.0 / (hi - lo));
            }
            j
        });
        Optimum { values: b.values(&b.u), jacobian }
    }
}

/// Levenberg–Marquardt from `start` or the scan's best point, as [`minimise`] takes it, to where
/// it stops.
pub fn descend<'a, P: LeastSquares>(
    problem: &'a P,
    neutral: &[f64],
    start: Option<&[f64]>,
    patience: usize,
) -> Option<Descent<'a, P>> {
    descend_with(problem, neutral, start, patience, false)
}

/// [`minimise`] from a scan's point, where a residual that jumps ([`LeastSquares::jumps`]) may
/// leave the forward chord no slope to read: where Levenberg–Marquardt stops, Gauss–Newton
/// steps on central chords follow while they pay ([`Boxed::unstick`]), then
/// Levenberg–Marquardt again.
pub fn minimise_from_scan<P: LeastSquares>(
    problem: &P,
    neutral: &[f64],
    start: &[f64],
    patience: usize,
) -> Option<Optimum> {
    descend_from_scan(problem, neutral, start, patience).map(Descent::optimum)
}

/// [`minimise_from_scan`] to where it stops, before the Jacobian there is taken.
pub fn descend_from_scan<'a, P: LeastSquares>(
    problem: &'a P,
    neutral: &[f64],
    start: &[f64],
    patience: usize,
) -> Option<Descent<'a, P>> {
    descend_with(problem, neutral, Some(start), patience, true)
}

fn descend_with<'a, P: LeastSquares>(
    problem: &'a P,
    neutral: &[f64],
    start: Option<&[f64]>,
    patience: usize,
    probe: bool,
) -> Option<Descent<'a, P>> {
    let mut b = boxed(problem);
    let u0 = match start {
        Some(v) => b.to_u(v),
        None => b.scan(&b.to_u(neutral), None),
    };
    b.set_params(&u0);
    let ftol = resolution(b.r.as_ref()?.len());
    let lm = LevenbergMarquardt::new().with_patience(patience).with_stepbound(0.5).with_ftol(ftol);
    let mut b = descent(&lm, b);
    if probe && problem.jumps() && b.unstick() {
        // The chord that read no slope is not to be kept.
        *b.chord.get_mut().unwrap_or_else(|p| p.into_inner()) = None;
        b = descent(&lm, b);
    }
    Some(Descent(b))
}

/// Levenberg–Marquardt from `b`'s point; where it ends on a point that cannot be evaluated
/// (the crate stops there), back at the point it started from.
fn descent<'a, P: LeastSquares>(lm: &LevenbergMarquardt<f64>, b: Boxed<'a, P>) -> Boxed<'a, P> {
    let (u, r) = (b.u.clone(), b.r.clone());
    let mut b = lm.clone().minimize(b).0;
    if b.r.is_none() {
        (b.u, b.r) = (u, r);
    }
    b
}

/// The best point of the scan of the box alone (`neutral` among its points, and `also`,
/// physical units, when given), physical units.
pub fn scan<P: LeastSquares>(problem: &P, neutral: &[f64], also: Option<&[f64]>) -> Vec<f64> {
    let b = boxed(problem);
    let also = also.map(|v| b.to_u(v));
    let u = b.scan(&b.to_u(neutral), also);
    b.values(&u)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y = a·e^(−b·t) sampled without noise: the optimum is the generating (a, b).
    struct Decay {
        t: Vec<f64>,
        y: Vec<f64>,
    }

    impl LeastSquares for Decay {
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.1, 10.0), (0.01, 5.0)]
        }
        fn residuals(&self, v: &[f64]) -> Option<DVector<f64>> {
            Some(DVector::from_iterator(
                self.t.len(),
                self.t.iter().zip(&self.y).map(|(t, y)| v[0] * (-v[1] * t).exp() - y),
            ))
        }
    }

    #[test]
    fn an_exponential_decay_is_fitted_to_its_generating_constants() {
        let t: Vec<f64> = (0..40).map(|i| f64::from(i) * 0.1).collect();
        let y = t.iter().map(|t| 2.5 * (-0.8 * t).exp()).collect();
        let p = Decay { t, y };
        let o = minimise(&p, &[1.0, 1.0], None, 100).unwrap();
        assert!((o.values[0] - 2.5).abs() < 1e-6 && (o.values[1] - 0.8).abs() < 1e-6, "{:?}", o.values);
        // The Jacobian in physical units: ∂r/∂a at t = 0 is 1, forward differences of 1 % of
        // the box read the curvature of ∂r/∂b only approximately.
        let j = o.jacobian.unwrap();
        assert!((j[(0, 0)] - 1.0).abs() < 1e-9, "{}", j[(0, 0)]);
        assert!(j[(10, 1)] < 0.0, "a faster decay lowers the curve");
    }

    /// Rosenbrock's valley as residuals (10·(y − x²), 1 − x): minimum 0 at (1, 1).
    struct Rosenbrock;

    impl LeastSquares for Rosenbrock {
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(-2.0, 2.0), (-1.0, 3.0)]
        }
        fn residuals(&self, v: &[f64]) -> Option<DVector<f64>> {
            Some(DVector::from_vec(vec![10.0 * (v[1] - v[0] * v[0]), 1.0 - v[0]]))
        }
    }

    #[test]
    fn rosenbrocks_valley_is_followed_to_its_minimum() {
        let o = minimise(&Rosenbrock, &[-1.5, 2.0], Some(&[-1.5, 2.0]), 200).unwrap();
        assert!((o.values[0] - 1.0).abs() < 1e-4 && (o.values[1] - 1.0).abs() < 1e-4, "{:?}", o.values);
    }

    /// A problem with a hole: the optimiser never returns a point it could not evaluate, and
    /// a start in the hole is refused.
    struct Holed;

    impl LeastSquares for Holed {
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.0, 4.0)]
        }
        fn residuals(&self, v: &[f64]) -> Option<DVector<f64>> {
            (v[0] < 3.0).then(|| DVector::from_vec(vec![v[0] - 1.0]))
        }
    }

    #[test]
    fn a_point_that_cannot_be_evaluated_is_never_the_answer() {
        assert!(minimise(&Holed, &[2.0], Some(&[3.5]), 50).is_none());
        let o = minimise(&Holed, &[2.0], None, 50).unwrap();
        assert!((o.values[0] - 1.0).abs() < 1e-9, "{:?}", o.values);
        assert_eq!(scan(&Holed, &[3.5], None), vec![1.0], "the scan's grid point nearest the minimum");
    }

    /// A decay y = a·e^(−b·t) through 400 noisy points (a fixed pseudo-random noise of sd
    /// 0.1), its evaluations counted.
    struct Noisy {
        t: Vec<f64>,
        y: Vec<f64>,
        evaluations: std::sync::atomic::AtomicUsize,
    }

    impl LeastSquares for Noisy {
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.1, 10.0), (0.01, 5.0)]
        }
        fn residuals(&self, v: &[f64]) -> Option<DVector<f64>> {
            self.evaluations.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let r = self.t.iter().zip(&self.y).map(|(t, y)| v[0] * (-v[1] * t).exp() - y);
            Some(DVector::from_iterator(self.t.len(), r))
        }
    }

    /// The noisy decay, its optimum and that optimum's standard errors (Gauss–Newton on the
    /// exact Jacobian).
    fn noisy_decay() -> (Noisy, [f64; 2], [f64; 2]) {
        let t: Vec<f64> = (0..400).map(|i| f64::from(i) / 100.0).collect();
        // A linear congruential generator's uniforms, scaled to sd 0.1.
        let mut state = 12345u64;
        let mut noise = || {
            state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 0.1 * 12f64.sqrt()
        };
        let y: Vec<f64> = t.iter().map(|t| 2.5 * (-0.8 * t).exp() + noise()).collect();
        // The optimum and its standard errors by Gauss–Newton on the exact Jacobian.
        let (mut v, mut cov) = ([2.0, 1.0], nalgebra::Matrix2::zeros());
        for _ in 0..50 {
            let (mut jtj, mut jtr, mut sse) = (nalgebra::Matrix2::zeros(), nalgebra::Vector2::zeros(), 0.0);
            for (t, y) in t.iter().zip(&y) {
                let e = (-v[1] * t).exp();
                let (r, j) = (v[0] * e - y, nalgebra::Vector2::new(e, -v[0] * t * e));
                (jtj, jtr, sse) = (jtj + j * j.transpose(), jtr + j * r, sse + r * r);
            }
            let inv = jtj.try_inverse().unwrap();
            let d = inv * jtr;
            (v, cov) = ([v[0] - d[0], v[1] - d[1]], inv * (sse / (t.len() as f64 - 2.0)));
        }
        (Noisy { t, y, evaluations: 0.into() }, v, [cov[(0, 0)].sqrt(), cov[(1, 1)].sqrt()])
    }

    /// The noisy decay fitted from `start` (given its optimum): how many standard errors each
    /// value lands from that optimum, and how many evaluations the fit took.
    fn fitted_from(start: impl Fn([f64; 2]) -> [f64; 2]) -> ([f64; 2], usize) {
        let (p, v, se) = noisy_decay();
        let o = minimise(&p, &[1.0, 1.0], Some(&start(v)), 100).unwrap();
        let off = [0, 1].map(|i| (o.values[i] - v[i]) / se[i]);
        (off, p.evaluations.load(std::sync::atomic::Ordering::Relaxed))
    }

    #[test]
    fn the_fit_stops_within_a_tenth_of_a_standard_error_once_a_step_buys_nothing_more() {
        let (off, used) = fitted_from(|_| [2.0, 1.0]);
        assert!(off.iter().all(|d| d.abs() < 0.1), "{off:?} standard errors from the optimum");
        // A few steps, each with its two differences, and the Jacobian at the optimum; not the
        // 300 the patience allows, spent moving the values by 10⁻¹⁰ of a standard error.
        assert!(used <= 20, "{used} evaluations");
    }

    #[test]
    fn a_chord_is_taken_again_only_once_the_point_has_moved_past_its_width() {
        // Started within half a chord's width of the optimum, every step stays inside it: the
        // start, one chord (two evaluations), two trial steps and the Jacobian at the optimum
        // (two more). A chord at each accepted step would make it 9.
        let (off, used) = fitted_from(|v| [v[0] + 0.004 * 9.9, v[1] - 0.004 * 4.99]);
        assert!(off.iter().all(|d| d.abs() < 0.1), "{off:?} standard errors from the optimum");
        assert!(used <= 7, "{used} evaluations");
    }

    #[test]
    fn a_descent_stops_where_the_fit_does_and_spares_the_jacobian_there() {
        let (p, _, _) = noisy_decay();
        let count = |p: &Noisy| p.evaluations.swap(0, std::sync::atomic::Ordering::Relaxed);
        let o = minimise(&p, &[1.0, 1.0], Some(&[2.0, 1.0]), 100).unwrap();
        let with = count(&p);
        let d = descend(&p, &[1.0, 1.0], Some(&[2.0, 1.0]), 100).unwrap();
        let without = count(&p);
        assert_eq!(d.values(), o.values, "the same values, to the bit");
        assert_eq!(with - without, 2, "the Jacobian at the optimum: a difference a parameter");
        let again = d.optimum();
        assert_eq!((again.values, again.jacobian), (o.values, o.jacobian));
    }
    /// A misfit in four parts (a recording set's runs), wavy in its first parameter, each
    /// part's evaluations counted; `whole` evaluates every part of every point.
    struct Parts {
        whole: bool,
        evaluated: std::sync::atomic::AtomicUsize,
    }

    impl Parts {
        fn part(&self, k: usize, v: &[f64]) -> [f64; 3] {
            self.evaluated.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let w = k as f64 + 1.0;
            [(v[0] - 2.7) * w, 0.5 * (3.0 * v[0] + v[1]).sin() * w, (v[1] - 0.3) * (w - 0.5)]
        }
    }

    impl LeastSquares for Parts {
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.0, 4.0), (-1.0, 1.0)]
        }
        fn residuals(&self, v: &[f64]) -> Option<DVector<f64>> {
            Some(DVector::from_iterator(12, (0..4).flat_map(|k| self.part(k, v))))
        }
        fn cost_above(&self, v: &[f64], bound: f64) -> Option<f64> {
            if self.whole {
                return self.residuals(v).map(|r| r.norm_squared());
            }
            let mut sum = 0.0;
            for k in (0..4).rev() {
                sum += self.part(k, v).iter().map(|x| x * x).sum::<f64>();
                if sum > bound {
                    return Some(sum);
                }
            }
            Some(sum)
        }
    }

    #[test]
    fn the_scan_stops_a_point_once_it_cannot_be_the_best_and_finds_what_a_whole_scan_does() {
        let parts = |whole| Parts { whole, evaluated: 0.into() };
        for (neutral, also) in [([0.5, 0.0], None), ([3.5, -0.5], Some([2.0, 0.8])), ([2.7, 0.3], None)] {
            let (pruned, whole) = (parts(false), parts(true));
            let found = scan(&pruned, &neutral, also.as_ref().map(|a| &a[..]));
            assert_eq!(found, scan(&whole, &neutral, also.as_ref().map(|a| &a[..])), "from {neutral:?}");
            let count = |p: &Parts| p.evaluated.load(std::sync::atomic::Ordering::Relaxed);
            // 5 × 5 points, the neutral one and `also`, four parts each.
            assert_eq!(count(&whole), 4 * (25 + 1 + usize::from(also.is_some())));
            assert!(count(&pruned) < count(&whole) * 2 / 3, "{} of {} parts", count(&pruned), count(&whole));
        }
    }
}
