//! Overload lamps: any amplifier output beyond ±1 machine unit.

use std::fmt;

/// Where an amplifier's lamp lights: beyond ±1 by more than rounding. A signal held at full
/// scale and read through a delay's interpolating polynomial comes back as 1 + 2.5·10⁻¹³;
/// that is no overload, and no scaling mends it.
pub const LAMP: f64 = 1.0 + 1e-9;

/// An amplifier that went beyond full scale, or a function generator driven outside its
/// input range: when first, and how far.
#[derive(Debug, Clone, PartialEq)]
pub struct Overload {
    pub component: String,
    pub kind: String,
    /// Problem time of the first instant beyond ±1 (or outside the range), s.
    pub first: f64,
    /// Largest |output|, machine units, and when; for a range lamp, the input furthest
    /// outside the range.
    pub peak: f64,
    pub peak_at: f64,
    /// The input range the block was driven outside of, for a range lamp.
    pub range: Option<(f64, f64)>,
}

impl fmt::Display for Overload {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.range {
            Some((lo, hi)) => write!(
                f,
                "overload: {} ({}) driven outside its input range [{lo}, {hi}] first at t = {:.4} s, input {:.3} at t = {:.4} s",
                self.component, self.kind, self.first, self.peak, self.peak_at
            ),
            None => write!(
                f,
                "overload: {} ({}) first at t = {:.4} s, peak {:.3} machine units at t = {:.4} s",
                self.component, self.kind, self.first, self.peak, self.peak_at
            ),
        }
    }
}

/// An amplifier's largest |output| over a run, machine units, and when (the scaling report).
#[derive(Debug, Clone, PartialEq)]
pub struct Peak {
    pub component: String,
    pub kind: String,
    pub peak: f64,
    /// Problem time, s.
    pub at: f64,
}

/// Watches the amplifiers after every step.
#[derive(Debug, Clone)]
pub(crate) struct Lamps {
    signals: Vec<u32>,
    /// One past the largest signal watched.
    bound: usize,
    /// Per amplifier, the largest |output| and when, while peaks are kept.
    peaks: Option<Vec<(f64, f64)>>,
    /// Per amplifier: (signal, first, peak, peak_at), `first` NaN while unlit.
    lit: Vec<(u32, f64, f64, f64)>,
    /// Per input range: the range, first, the input furthest out, how far, and when.
    ranges: Vec<(crate::components::Range, f64, f64, f64, f64)>,
}

impl Lamps {
    pub fn new(amplifiers: &[u32], ranges: &[crate::components::Range]) -> Self {
        let bound = amplifiers.iter().map(|&s| s as usize + 1).max().unwrap_or(0);
        Lamps {
            signals: amplifiers.to_vec(),
            bound,
            peaks: None,
            lit: amplifiers.iter().map(|&s| (s, f64::NAN, 0.0, 0.0)).collect(),
            ranges: ranges.iter().map(|r| (*r, f64::NAN, 0.0, 0.0, 0.0)).collect(),
        }
    }

    /// Checks the input ranges at problem time `t`; true when any is left now (a NaN input
    /// leaves every range).
    #[inline]
    pub fn check_ranges(&mut self, t: f64, v: &[f64]) -> bool {
        // The common case, every input within its range, without a branch per range.
        let within = self.ranges.iter().fold(true, |ok, (r, ..)| {
            let u = r.input.read(v);
            ok & (u >= r.lo) & (u <= r.hi)
        });
        if within {
            return false;
        }
        let mut any = false;
        for (r, first, worst, by, at) in &mut self.ranges {
            let u = r.input.read(v);
            if u >= r.lo && u <= r.hi {
                continue;
            }
            any = true;
            let out = if u.is_nan() { f64::INFINITY } else { (r.lo - u).max(u - r.hi) };
            if first.is_nan() {
                *first = t;
            }
            if out > *by {
                (*worst, *by, *at) = (u, out, t);
            }
        }
        any
    }

    /// Checks the signals at problem time `t`; true when any amplifier is overloaded now.
    #[inline]
    #[allow(clippy::needless_range_loop)] // four lanes, side by side
    pub fn check(&mut self, t: f64, v: &[f64], within: Option<bool>) -> bool {
        if let Some(peaks) = &mut self.peaks {
            for (&s, (peak, at)) in self.signals.iter().zip(peaks.iter_mut()) {
                let a = v[s as usize].abs();
                if a > *peak || a.is_nan() {
                    (*peak, *at) = (a, t);
                }
            }
        }
        if within == Some(true) {
            return false;
        }
        // The common case, every amplifier within range, without a branch per amplifier. A NaN
        // fails `≤ 1` and so takes the full check.
        let v = &v[..self.bound]; // every watched signal is below `bound`: this is the check
        let read = |s: u32| {
            // SAFETY: `s` is one of `signals`, each below `bound`, and `v` has `bound` elements.
            unsafe { *v.get_unchecked(s as usize) }
        };
        let mut ok = [true; 4];
        let mut chunks = self.signals.chunks_exact(4);
        for c in &mut chunks {
            for j in 0..4 {
                ok[j] &= read(c[j]).abs() <= LAMP;
            }
        }
        for &s in chunks.remainder() {
            ok[0] &= read(s).abs() <= LAMP;
        }
        let within = ok.iter().all(|&b| b);
        if within {
            return false;
        }
        let mut any = false;
        for (s, first, peak, peak_at) in &mut self.lit {
            let a = v[*s as usize].abs();
            // A NaN output is an overload too: the amplifier has left every range.
            if a > LAMP || a.is_nan() {
                any = true;
                if first.is_nan() {
                    *first = t;
                }
                if a > *peak || a.is_nan() || peak.is_nan() {
                    *peak = a;
                    *peak_at = t;
                }
            }
        }
        any
    }

    /// Keep every amplifier's peak from now on.
    pub fn keep_peaks(&mut self) {
        self.peaks = Some(vec![(0.0, 0.0); self.signals.len()]);
    }

    /// Every amplifier's peak, in signal order; empty unless kept.
    pub fn peaks(&self, name: impl Fn(u32) -> (String, String)) -> Vec<Peak> {
        let Some(peaks) = &self.peaks else { return Vec::new() };
        self.signals
            .iter()
            .zip(peaks)
            .map(|(&s, &(peak, at))| {
                let (component, kind) = name(s);
                Peak { component, kind, peak, at }
            })
            .collect()
    }

    pub fn report(&self, name: impl Fn(u32) -> (String, String)) -> Vec<Overload> {
        let mut out: Vec<Overload> = self
            .lit
            .iter()
            .filter(|(_, first, ..)| !first.is_nan())
            .map(|&(s, first, peak, peak_at)| {
                let (component, kind) = name(s);
                Overload { component, kind, first, peak, peak_at, range: None }
            })
            .collect();
        for &(r, first, worst, _, at) in &self.ranges {
            if !first.is_nan() {
                let (component, kind) = name(r.signal);
                out.push(Overload { component, kind, first, peak: worst, peak_at: at, range: Some((r.lo, r.hi)) });
            }
        }
        out.sort_by(|a, b| a.first.total_cmp(&b.first));
        out
    }
}
