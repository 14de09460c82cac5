//! Overload lamps: any amplifier output beyond ±1 machine unit.

use std::fmt;

/// An amplifier that went beyond full scale: when first, and how far.
#[derive(Debug, Clone, PartialEq)]
pub struct Overload {
    pub component: String,
    pub kind: String,
    /// Problem time of the first sample beyond ±1, s.
    pub first: f64,
    /// Largest |output|, machine units, and when.
    pub peak: f64,
    pub peak_at: f64,
}

impl fmt::Display for Overload {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "overload: {} ({}) first at t = {:.4} s, peak {:.3} machine units at t = {:.4} s",
            self.component, self.kind, self.first, self.peak, self.peak_at
        )
    }
}

/// Watches the amplifiers after every step.
#[derive(Debug, Clone)]
pub(crate) struct Lamps {
    /// Per amplifier: (signal, first, peak, peak_at), `first` NaN while unlit.
    lit: Vec<(u32, f64, f64, f64)>,
}

impl Lamps {
    pub fn new(amplifiers: &[u32]) -> Self {
        Lamps { lit: amplifiers.iter().map(|&s| (s, f64::NAN, 0.0, 0.0)).collect() }
    }

    /// Checks the signals at problem time `t`; true when any amplifier is overloaded now.
    #[inline]
    pub fn check(&mut self, t: f64, v: &[f64]) -> bool {
        let mut any = false;
        for (s, first, peak, peak_at) in &mut self.lit {
            let a = v[*s as usize].abs();
            if a > 1.0 {
                any = true;
                if first.is_nan() {
                    *first = t;
                }
                if a > *peak {
                    *peak = a;
                    *peak_at = t;
                }
            }
        }
        any
    }

    pub fn report(&self, name: impl Fn(u32) -> (String, String)) -> Vec<Overload> {
        let mut out: Vec<Overload> = self
            .lit
            .iter()
            .filter(|(_, first, ..)| !first.is_nan())
            .map(|&(s, first, peak, peak_at)| {
                let (component, kind) = name(s);
                Overload { component, kind, first, peak, peak_at }
            })
            .collect();
        out.sort_by(|a, b| a.first.total_cmp(&b.first));
        out
    }
}
