//! What a run's pens did, in their physical units: peak and when, final value, RMS, travel,
//! rises through zero, first overload and settling time. One summary for every command that
//! tabulates runs (`sweep`, `compare`).

use crate::recorder::{sample_time, Run};

/// The settling band: ±2 % of the pen's full scale around its final value.
pub const BAND: f64 = 0.02;
/// A pen that enters its band only in the last tenth of the run is not counted as settled.
pub const TAIL: f64 = 0.1;

/// The first sample time after which `x` stays within ±`band` of its last value; `None` when
/// that time falls in the last tenth of the run (the band held too briefly to tell a settled
/// pen from a moving one) or the last value is not finite.
pub fn settling(t: &[f64], x: &[f64], band: f64) -> Option<f64> {
    let (&last, &t_end) = (x.last()?, t.last()?);
    if !last.is_finite() {
        return None;
    }
    let start = match x.iter().rposition(|v| v.is_nan() || (v - last).abs() > band) {
        None => t[0],
        Some(k) => t[k + 1],
    };
    (start <= t_end - TAIL * (t_end - t[0])).then_some(start)
}

/// What one pen did in one run, in its physical units.
#[derive(Debug, Clone, PartialEq)]
pub struct PenStats {
    pub pen: String,
    pub unit: String,
    /// The sample of largest magnitude, with its sign, and when (on the sample grid).
    pub peak: f64,
    pub peak_at: f64,
    /// The largest magnitude of a sample that is a number.
    pub max_abs: f64,
    pub rms: f64,
    /// Σ |xₖ₊₁ − xₖ|: how far the pen's needle travelled.
    pub travel: f64,
    /// How many times it rose through zero (from ≤ 0 to > 0).
    pub rises: usize,
    pub last: f64,
    /// When the pen's amplifier first overloaded.
    pub overload: Option<f64>,
    /// When it settled within ±[`BAND`] of its full scale of its final value ([`settling`]);
    /// none for a run that halted.
    pub settling: Option<f64>,
}

impl PenStats {
    /// Pen `id` of `run`, when the run recorded it.
    pub fn of(run: &Run, id: &str) -> Option<PenStats> {
        let rec = &run.recording;
        let i = rec.pen(id)?;
        let p = &rec.pens[i];
        let x = rec.physical(i);
        let (k, peak) = x.iter().enumerate().fold((0, 0.0f64), |(k, m), (j, &v)| {
            if v.abs() > m.abs() || v.is_nan() && !m.is_nan() {
                (j, v)
            } else {
                (k, m)
            }
        });
        // Sample instants as the CSV writes them: 10.79, not 10.790000000000001.
        let on_grid = |t: f64| sample_time(t, rec.sample).parse().unwrap_or(t);
        let n = x.len().max(1) as f64;
        Some(PenStats {
            pen: id.to_string(),
            unit: p.unit.clone(),
            peak,
            peak_at: rec.t.get(k).copied().map_or(0.0, on_grid),
            max_abs: x.iter().fold(0.0f64, |a, v| a.max(v.abs())),
            rms: (x.iter().map(|v| v * v).sum::<f64>() / n).sqrt(),
            travel: x.windows(2).map(|w| (w[1] - w[0]).abs()).sum(),
            rises: x.windows(2).filter(|w| w[0] <= 0.0 && w[1] > 0.0).count(),
            last: x.last().copied().unwrap_or(f64::NAN),
            overload: run.overloads.iter().find(|o| o.component == p.signal).map(|o| o.first),
            settling: if run.halted { None } else { settling(&rec.t, &x, BAND * p.full_scale.abs()).map(on_grid) },
        })
    }
}

/// Each pen of `pens` that `run` recorded.
pub fn summarise(run: &Run, pens: &[String]) -> Vec<PenStats> {
    pens.iter().filter_map(|id| PenStats::of(run, id)).collect()
}
