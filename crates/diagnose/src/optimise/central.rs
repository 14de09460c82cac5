//! Central chords, for residuals that jump: a recorded relay's output, or a thermostat's
//! state, flips at a sample as a switching instant crosses it, so the misfit is V-shaped in the
//! instant, and a forward chord from a point past the optimum reads only the samples it would
//! spoil, which match now: no slope at all. A chord read either side of the point reads the
//! samples mismatched now too ([`minimise_from_scan`](super::minimise_from_scan)).

use super::{Boxed, LeastSquares, RESOLVED, STEP};
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;

/// Rounds of central chords at most, each a Gauss–Newton step lengthened while it pays.
const ROUNDS: usize = 8;

impl<P: LeastSquares> Boxed<'_, P> {
    /// Gauss–Newton steps on central chords (the residuals read a chord's width either side),
    /// each doubled while the sum of squares keeps falling, for as long as a step lowers it by
    /// more than the residuals resolve; whether the point moved.
    pub(super) fn unstick(&mut self) -> bool {
        let mut moved = false;
        for _ in 0..ROUNDS {
            let Some(r0) = self.r.clone() else { break };
            let c0 = r0.norm_squared();
            let Some(d) = self.central(&r0).and_then(|j| newton(&j, &r0)) else { break };
            let mut best: Option<(DVector<f64>, f64, DVector<f64>)> = None;
            let mut a = 1.0;
            while a <= 64.0 {
                let u = (&self.u + &d * a).map(|x| x.clamp(0.0, 1.0));
                let Some(r) = self.eval(&u) else { break };
                let c = r.norm_squared();
                let floor = best.as_ref().map_or(c0 * (1.0 - RESOLVED / r0.len().max(1) as f64), |b| b.1);
                if c.is_nan() || c >= floor {
                    break;
                }
                best = Some((u, c, r));
                a *= 2.0;
            }
            let Some((u, _, r)) = best else { break };
            (self.u, self.r, moved) = (u, Some(r), true);
        }
        moved
    }

    /// The chord Jacobian read a chord's width either side of the point (one side on the box's
    /// edge), `r0` the residuals there.
    fn central(&self, r0: &DVector<f64>) -> Option<DMatrix<f64>> {
        let cols: Vec<Option<DVector<f64>>> = (0..self.u.len())
            .into_par_iter()
            .map(|j| {
                let at = |h: f64| {
                    let mut v = self.u.clone();
                    v[j] = (v[j] + h).clamp(0.0, 1.0);
                    let h = v[j] - self.u[j];
                    (h != 0.0).then(|| self.eval(&v).map(|r| (r, h)))
                };
                match (at(STEP), at(-STEP)) {
                    (Some(Some((a, ha))), Some(Some((b, hb)))) => Some((a - b) / (ha - hb)),
                    (Some(Some((a, h))), None) | (None, Some(Some((a, h)))) => Some((a - r0) / h),
                    _ => None,
                }
            })
            .collect();
        let mut jac = DMatrix::zeros(r0.len(), self.u.len());
        for (j, c) in cols.into_iter().enumerate() {
            jac.set_column(j, &c?);
        }
        Some(jac)
    }
}

/// The Gauss–Newton step −(JᵀJ)⁻¹Jᵀr, along the columns that see anything.
fn newton(j: &DMatrix<f64>, r: &DVector<f64>) -> Option<DVector<f64>> {
    let seen: Vec<usize> = (0..j.ncols()).filter(|&c| j.column(c).norm() > 0.0).collect();
    let js = j.select_columns(&seen);
    let d = (js.transpose() * &js).try_inverse()? * (js.transpose() * r);
    let mut step = DVector::zeros(j.ncols());
    for (k, &c) in seen.iter().enumerate() {
        step[c] = -d[k];
    }
    Some(step)
}

#[cfg(test)]
mod tests {
    use super::super::minimise_from_scan;
    use super::*;

    /// A relay's output recorded at 200 samples: +1 before its switching instant, −1 after,
    /// the recording's instant 0.3, the model's the parameter s in [0, 1]. A residual is 2 at
    /// each sample between the two instants, 0 elsewhere: the sum of squares is V-shaped in s.
    struct Relay {
        jumps: bool,
    }

    impl LeastSquares for Relay {
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.0, 1.0)]
        }
        fn residuals(&self, v: &[f64]) -> Option<DVector<f64>> {
            let relay = |at: f64, t: f64| if t < at { 1.0 } else { -1.0 };
            Some(DVector::from_iterator(
                200,
                (0..200).map(|k| k as f64 / 200.0).map(|t| relay(v[0], t) - relay(0.3, t)),
            ))
        }
        fn jumps(&self) -> bool {
            self.jumps
        }
    }

    #[test]
    fn a_switching_instant_past_the_recording_s_is_followed_back_by_central_chords() {
        // From 0.5 a forward chord spoils only samples that match now: it reads no slope, and
        // Levenberg–Marquardt stays.
        let stays = minimise_from_scan(&Relay { jumps: false }, &[0.5], &[0.5], 20).unwrap();
        assert!((stays.values[0] - 0.5).abs() < 0.01, "{:?}", stays.values);
        let found = minimise_from_scan(&Relay { jumps: true }, &[0.5], &[0.5], 20).unwrap();
        assert!((found.values[0] - 0.3).abs() <= 0.005, "{:?}", found.values);
    }
}
