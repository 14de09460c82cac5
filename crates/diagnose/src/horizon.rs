//! Scans over a growing horizon, for records that hold many periods of a cycle.
//!
//! A limit cycle (a thermostat's, a relay oscillator's) recorded over many periods makes the
//! misfit wave along any parameter that moves the period: a few per cent off, the cycle slips
//! a whole period by the end of a run, and the misfit has a valley for every slip. A scan's
//! grid on the whole record then lands in a valley beside the truth's (a heater 15 % weak over
//! 400 s of a thermostat: 0.5, its bound, for 0.85). Over the first periods alone the misfit
//! has one valley. So where some run holds at least [`MANY`] cycles, each hypothesis is also
//! scanned on the first part of every run, the part holding about [`FIRST`] cycles (at least a
//! sixteenth of it), and the point found followed by Levenberg–Marquardt as the horizon
//! doubles, each fit starting in the valley the last one found, where the longer record's
//! misfit has its own; the scan keeps whichever point, this or the whole record's, fits the
//! whole record better (`fit::scan_only`).
//!
//! A cycle is counted as two crossings of a channel about its running mean (a centred window
//! of an eighth of the run), each crossing at least three times the channel's noise away from
//! it (the noise from the median of its first differences, which a jump, such as a relay's,
//! does not inflate).

use crate::recordings::Measured;
use std::collections::BTreeMap;

/// From this many cycles in some run on some channel, a set is scanned over a growing horizon.
pub const MANY: usize = 8;
/// The first horizon holds about this many cycles of the run that holds the most.
pub const FIRST: usize = 2;

/// How many cycles the channel `x` holds (see the module's notes).
pub fn cycles(x: &[f64]) -> usize {
    let m = x.len();
    if m < 16 {
        return 0;
    }
    let half = (m / 16).max(1);
    let mut sums = Vec::with_capacity(m + 1);
    sums.push(0.0);
    for v in x {
        sums.push(sums.last().unwrap() + v);
    }
    let (_, noise) = steps(x);
    let band = 3.0 * noise.max(1e-12 * x.iter().fold(0.0f64, |a, v| a.max(v.abs())));
    let (mut side, mut crossings) = (0i8, 0usize);
    for (i, v) in x.iter().enumerate() {
        let (lo, hi) = (i.saturating_sub(half), (i + half + 1).min(m));
        let d = v - (sums[hi] - sums[lo]) / (hi - lo) as f64;
        let now = if d > band {
            1
        } else if d < -band {
            -1
        } else {
            side
        };
        if now != side && side != 0 {
            crossings += 1;
        }
        side = now;
    }
    crossings / 2
}

/// The most cycles any run of `runs` holds on any of its channels.
pub fn most_cycles(runs: &[Measured]) -> usize {
    runs.iter().flat_map(|r| r.channels.values().map(|x| cycles(x))).max().unwrap_or(0)
}

/// Whether some run of `runs` holds [`MANY`] cycles or more.
pub fn cycling(runs: &[Measured]) -> bool {
    most_cycles(runs) >= MANY
}

/// Whether some channel of some run of `runs` jumps: a change from one sample to the next of
/// more than a twentieth of the channel's range and ten times its noise (from the median of
/// its first differences) — a relay's output, a thermostat's state, recorded.
pub fn jumping(runs: &[Measured]) -> bool {
    runs.iter().flat_map(|r| r.channels.values()).filter(|x| x.len() > 2).any(|x| {
        let (lo, hi) = x.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(*v), b.max(*v)));
        let (most, noise) = steps(x);
        most > (0.05 * (hi - lo)).max(10.0 * noise) && hi > lo
    })
}

/// The largest change of `x` from one sample to the next, and its noise from the median of
/// those changes (σ = 1.4826 · median |Δx| / √2, which a few jumps do not move); `x` holds at
/// least two samples.
fn steps(x: &[f64]) -> (f64, f64) {
    let mut d: Vec<f64> = x.windows(2).map(|w| (w[1] - w[0]).abs()).collect();
    d.sort_by(f64::total_cmp);
    (d[d.len() - 1], 1.4826 * d[d.len() / 2] / std::f64::consts::SQRT_2)
}

/// The share of every run the first horizon takes (about [`FIRST`] cycles of the run that
/// holds the most, at least a sixteenth: four horizons at most before the whole), or `None`
/// where no run holds [`MANY`] cycles.
pub fn first_share(runs: &[Measured]) -> Option<f64> {
    let most = most_cycles(runs);
    (most >= MANY).then(|| (FIRST as f64 / most as f64).max(1.0 / 16.0))
}

/// The run's first samples, up to a `share` of its duration (at least ten): the same run, its
/// inputs as they are, simulated to its last instant.
pub fn prefix(r: &Measured, share: f64) -> Measured {
    let (t0, t1) = (r.t[0], *r.t.last().unwrap());
    let until = t0 + share * (t1 - t0);
    let n = r.t.partition_point(|&t| t <= until).clamp(10.min(r.t.len()), r.t.len());
    let cut = |m: &BTreeMap<String, Vec<f64>>| m.iter().map(|(c, v)| (c.clone(), v[..n].to_vec())).collect();
    Measured {
        name: r.name.clone(),
        spec: r.spec.clone(),
        file: r.file.clone(),
        t: r.t[..n].to_vec(),
        channels: cut(&r.channels),
        columns: cut(&r.columns),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn noisy(f: impl Fn(f64) -> f64, n: usize, sigma: f64) -> Vec<f64> {
        // A fixed, deterministic noise (a linear congruential generator, uniform ±√3σ).
        let mut s: u64 = 12345;
        (0..n)
            .map(|i| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                let u = (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
                f(i as f64) + sigma * 12f64.sqrt() * u
            })
            .collect()
    }

    #[test]
    fn a_sine_holds_its_periods_and_a_step_response_or_noise_none() {
        // 15 periods of 40 samples, 1 % noise: 15 cycles counted (one may fall to the window's
        // ends).
        let sine = noisy(|i| (std::f64::consts::TAU * i / 40.0).sin(), 600, 0.01);
        assert!((14..=15).contains(&cycles(&sine)), "{}", cycles(&sine));
        // A relay's on/off square wave rising from a warm-up: its jumps do not make it noisy.
        let relay = noisy(|i| if i < 100.0 || (i as usize / 20).is_multiple_of(2) { 1.0 } else { 0.0 }, 600, 0.002);
        assert!((11..=13).contains(&cycles(&relay)), "{}", cycles(&relay));
        let step = noisy(|i| 1.0 - (-i / 50.0).exp() * (i / 30.0).cos(), 600, 0.01);
        assert!(cycles(&step) <= 2, "{}", cycles(&step));
        let white = noisy(|_| 0.0, 600, 0.05);
        assert_eq!(cycles(&white), 0);
    }

    #[test]
    fn a_relay_output_jumps_and_a_noisy_or_fast_smooth_signal_does_not() {
        let relay = noisy(|i| if (i as usize / 20).is_multiple_of(2) { 1.0 } else { -1.0 }, 600, 0.005);
        let sine = noisy(|i| (std::f64::consts::TAU * i / 40.0).sin(), 600, 0.02);
        let ramp = noisy(|i| (i / 30.0).min(1.0), 600, 0.0);
        let run = |x: Vec<f64>| {
            let mut r = measured((0..x.len()).map(|i| i as f64 * 0.01).collect());
            r.channels.insert("x".into(), x);
            r
        };
        assert!(jumping(&[run(relay)]));
        assert!(!jumping(&[run(sine)]));
        assert!(!jumping(&[run(ramp)]), "a ramp of 30 samples is no jump");
    }

    /// A run of no channels sampled at `t`.
    fn measured(t: Vec<f64>) -> Measured {
        let at = patchboard_patch::Location::file(std::path::Path::new("r.csv"));
        let spec = crate::manifest::RunSpec {
            name: "r".into(),
            file: None,
            inputs: Vec::new(),
            duration: None,
            role: Default::default(),
            location: at,
        };
        Measured {
            name: "r".into(),
            spec,
            file: "r.csv".into(),
            t,
            channels: BTreeMap::new(),
            columns: BTreeMap::new(),
        }
    }

    #[test]
    fn a_prefix_keeps_the_first_samples_of_every_column() {
        let mut r = measured((0..100).map(|i| i as f64 * 0.5).collect());
        r.channels.insert("x".into(), (0..100).map(f64::from).collect());
        // A quarter of 49.5 s: the samples to 12.375 s.
        let p = prefix(&r, 0.25);
        assert_eq!(p.t.len(), 25);
        assert_eq!(p.channels["x"].len(), 25);
        assert_eq!(*p.t.last().unwrap(), 12.0);
        assert_eq!(prefix(&r, 0.01).t.len(), 10, "at least ten samples");
    }
}
