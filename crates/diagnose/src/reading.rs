//! A simulation read where it is compared: at the recorded instants, from the engine's own
//! step interpolant, with every command change and mode change located as a run locates them.
//!
//! Nothing is resampled. A lag on the reading (a slow transducer, the recorder) needs the
//! signal between the recorded instants, so a model with a lag reads a finer set that holds
//! them — each recorded interval cut in `SUBDIVIDE`, from t = 0 on — and both sides of every
//! discontinuity (`RunConfig::knots`); the lag is then exact for a signal linear between those
//! points and jumping at the knots.

use patchboard_engine::Recording;
use std::collections::BTreeMap;
use std::sync::Arc;

/// The predicted channels of one run at its measured instants, the pens' units.
pub type Prediction = BTreeMap<String, Vec<f64>>;

/// Into how many pieces a lagged reading cuts each recorded interval: linear interpolation's
/// error, (Δ/4)²·|ÿ|/8, is then a sixteenth of what the recorded instants alone would give.
pub const SUBDIVIDE: usize = 4;

/// The instants to read a run at: the recorded ones, or with a lag a finer set from 0 that
/// holds them, and where each recorded instant stands in it.
pub fn instants(recorded: &[f64], lagged: bool) -> (Arc<[f64]>, Option<Vec<usize>>) {
    if !lagged || recorded.is_empty() {
        return (recorded.into(), None);
    }
    let typical = if recorded.len() > 1 {
        (recorded[recorded.len() - 1] - recorded[0]) / (recorded.len() - 1) as f64
    } else {
        recorded[0].max(1e-3)
    };
    let mut t = Vec::with_capacity(recorded.len() * SUBDIVIDE + 8);
    let mut at = Vec::with_capacity(recorded.len());
    // From 0 to the first sample, at the typical spacing cut as finely.
    let lead = (recorded[0] / typical * SUBDIVIDE as f64).ceil() as usize;
    t.extend((0..lead).map(|k| recorded[0] * k as f64 / lead as f64));
    for (k, &tk) in recorded.iter().enumerate() {
        if k > 0 {
            let t0 = recorded[k - 1];
            t.extend((1..SUBDIVIDE).map(|j| t0 + (tk - t0) * j as f64 / SUBDIVIDE as f64));
        }
        at.push(t.len());
        t.push(tk);
    }
    (t.into(), Some(at))
}

/// One run as simulated: each pen's physical values at the instants read, and both sides of
/// each discontinuity when the reading is lagged.
#[derive(Debug, Clone, PartialEq)]
pub struct Simulated {
    pub t: Arc<[f64]>,
    /// Where each recorded instant stands in `t` (`None`: `t` is the recorded instants).
    pub at: Option<Vec<usize>>,
    pub channels: BTreeMap<String, Vec<f64>>,
    /// The knots' times, and per channel each knot's values just before and just after: flat,
    /// as a held column makes a knot of every sample (a map per knot took eight times what the
    /// cache counted, 0.8 GB of a diagnosis bounded at 240 MB).
    pub knots: Vec<f64>,
    pub sides: BTreeMap<String, Vec<(f64, f64)>>,
    /// Whether an amplifier overloaded.
    pub overloaded: bool,
}

impl Simulated {
    /// From a run's recording at `t`.
    pub fn new(rec: &Recording, t: Arc<[f64]>, at: Option<Vec<usize>>, overloaded: bool) -> Simulated {
        let channels = rec.pens.iter().enumerate().map(|(i, p)| (p.id.clone(), rec.physical(i))).collect();
        let knots = rec.knots.iter().map(|k| k.t).collect();
        let sides = rec
            .pens
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let both = rec.knots.iter().map(|k| (p.physical(k.before[i]), p.physical(k.after[i]))).collect();
                (p.id.clone(), both)
            })
            .collect();
        Simulated { t, at, channels, knots, sides, overloaded }
    }

    /// How many numbers it holds (for the cache's bound).
    pub fn size(&self) -> usize {
        self.t.len() * (1 + self.channels.len()) + self.knots.len() * (1 + 2 * self.sides.len())
    }

    /// A channel at the recorded instants, through the lags (τ, s) that act on it.
    pub fn read(&self, channel: &str, lags: &[f64]) -> Option<Vec<f64>> {
        let y = self.channels.get(channel)?;
        let lags: Vec<f64> = lags.iter().copied().filter(|&tau| tau > 0.0).collect();
        let Some(at) = &self.at else { return Some(y.clone()) };
        if lags.is_empty() {
            return Some(at.iter().map(|&k| y[k]).collect());
        }
        // The samples and the knots merged in time order (a knot's two sides before a sample
        // at its instant, which is the side after), each sample's place kept.
        let mut t = Vec::with_capacity(y.len() + 2 * self.knots.len());
        let mut v = Vec::with_capacity(t.capacity());
        let mut place = vec![0usize; y.len()];
        let sides = self.sides.get(channel).map_or(&[][..], Vec::as_slice);
        let mut knots = self.knots.iter().zip(sides).peekable();
        for (k, (&tk, &yk)) in self.t.iter().zip(y).enumerate() {
            while let Some((&kt, &(b, a))) = knots.next_if(|(kt, _)| **kt <= tk) {
                t.extend([kt, kt]);
                v.extend([b, a]);
            }
            place[k] = t.len();
            t.push(tk);
            v.push(yk);
        }
        for tau in lags {
            first_order_lag(&t, &mut v, tau);
        }
        Some(at.iter().map(|&k| v[place[k]]).collect())
    }
}

/// y ← the response of τ·ẏf + yf = y from yf = y at the first instant, for y linear between
/// the instants `t` and jumping where two instants coincide (exact for such a y).
pub fn first_order_lag(t: &[f64], y: &mut [f64], tau: f64) {
    if y.is_empty() || tau <= 0.0 {
        return;
    }
    let mut f = y[0];
    let mut u0 = y[0];
    for k in 0..y.len() {
        let u1 = y[k];
        let h = if k == 0 { 0.0 } else { t[k] - t[k - 1] };
        if h > 0.0 {
            let a = (-h / tau).exp();
            let b = tau / h * (1.0 - a);
            f = a * f + u1 - a * u0 - (u1 - u0) * b;
        }
        u0 = u1;
        y[k] = f;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// τ·ẏ + y = t from y(0) = 0 is y = t − τ(1 − e^(−t/τ)), on uneven instants too; a jump
    /// (two equal instants) passes through the lag continuously.
    #[test]
    fn the_lag_is_exact_for_a_ramp_and_continuous_over_a_jump() {
        let tau = 0.05;
        let t: Vec<f64> = (0..200).map(|k| 0.01 * k as f64 + 0.003 * ((k * 7) % 3) as f64).collect();
        let mut y = t.clone();
        first_order_lag(&t, &mut y, tau);
        for (tk, v) in t.iter().zip(&y) {
            let exact = tk - tau * (1.0 - (-(tk - t[0]) / tau).exp()) - t[0] * (-(tk - t[0]) / tau).exp();
            assert!((v - exact).abs() < 1e-12, "{tk}: {v} against {exact}");
        }
        // A unit step at 0.1: 1 − e^(−(t − 0.1)/τ) after it.
        let t = [0.0, 0.05, 0.1, 0.1, 0.15, 0.2];
        let mut y = [0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        first_order_lag(&t, &mut y, tau);
        assert_eq!(y[3], 0.0);
        for k in 4..6 {
            assert!((y[k] - (1.0 - (-(t[k] - 0.1) / tau).exp())).abs() < 1e-12);
        }
    }

    #[test]
    fn a_lagged_reading_holds_every_recorded_instant() {
        let rec = [0.3, 0.4, 0.6];
        let (t, at) = instants(&rec, true);
        let at = at.unwrap();
        assert_eq!(t[0], 0.0);
        for (k, &i) in at.iter().enumerate() {
            assert_eq!(t[i], rec[k]);
        }
        assert!(t.windows(2).all(|w| w[1] > w[0]));
        assert_eq!(at[2] - at[1], SUBDIVIDE);
    }
}
