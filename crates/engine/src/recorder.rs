//! The recorder: pens sampled at fixed instants, in machine units; read in physical units.

use crate::overload::Overload;
use patchboard_patch::Pen;
use std::io::{self, Write};

/// What a run recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Problem time of each sample, s: multiples of `sample`.
    pub t: Vec<f64>,
    /// The sample interval, s; 0 when the samples were taken at given instants
    /// (`RunConfig::instants`).
    pub sample: f64,
    pub pens: Vec<Pen>,
    /// Per pen, the machine-unit value at each sample.
    pub traces: Vec<Vec<f64>>,
    /// Both sides of every discontinuity, in time order, when the run was asked for them
    /// (`RunConfig::knots`).
    pub knots: Vec<Knot>,
}

/// The pens on both sides of an instant where they may jump: a command breakpoint or a located
/// mode change. Machine units, one number per pen.
#[derive(Debug, Clone, PartialEq)]
pub struct Knot {
    /// Problem time, s.
    pub t: f64,
    pub before: Vec<f64>,
    pub after: Vec<f64>,
}

/// A number in its shortest form that reads back exactly: `0.35`, `1e-300`, `2271.3597…`.
pub fn shortest(v: f64) -> String {
    if v == 0.0 {
        return "0".into(); // and never `-0`
    }
    let plain = format!("{v}");
    let exp = format!("{v:e}");
    if exp.len() < plain.len() {
        exp
    } else {
        plain
    }
}

/// A sample time, a multiple of the interval, written with the interval's decimals: `0.35`,
/// never `0.35000000000000003`; with no interval (samples at given instants), the time in its
/// shortest exact form.
pub fn sample_time(t: f64, sample: f64) -> String {
    if sample <= 0.0 {
        return shortest(t);
    }
    let decimals = format!("{sample}").split_once('.').map_or(0, |(_, d)| d.len());
    let s = format!("{t:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

impl Recording {
    pub fn new(pens: Vec<Pen>, sample: f64) -> Self {
        let traces = vec![Vec::new(); pens.len()];
        Recording { t: Vec::new(), sample, pens, traces, knots: Vec::new() }
    }

    pub fn pen(&self, id: &str) -> Option<usize> {
        self.pens.iter().position(|p| p.id == id)
    }

    /// A pen's samples in physical units.
    pub fn physical(&self, pen: usize) -> Vec<f64> {
        let p = &self.pens[pen];
        self.traces[pen].iter().map(|&m| p.physical(m)).collect()
    }

    /// A pen's samples normalised to its full scale (±1), with the quantity's sign.
    pub fn normalised(&self, pen: usize) -> Vec<f64> {
        let p = &self.pens[pen];
        self.traces[pen].iter().map(|&m| if p.invert { -m } else { m }).collect()
    }

    /// A pen's samples in physical units, by id.
    pub fn column(&self, id: &str) -> Option<Vec<f64>> {
        self.pen(id).map(|i| self.physical(i))
    }

    /// CSV: `t` then one column per pen in physical units, named by the pen id; every number in
    /// its shortest exact form.
    pub fn write_csv(&self, mut w: impl Write) -> io::Result<()> {
        crate::csv::row(&mut w, std::iter::once("t").chain(self.pens.iter().map(|p| p.id.as_str())))?;
        let cols: Vec<Vec<f64>> = (0..self.pens.len()).map(|i| self.physical(i)).collect();
        for (k, t) in self.t.iter().enumerate() {
            let numbers = cols.iter().map(|c| shortest(c[k]));
            crate::csv::row(&mut w, std::iter::once(sample_time(*t, self.sample)).chain(numbers))?;
        }
        Ok(())
    }
}

/// One whole run: the recording, the overload lamps, and how the solver fared.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub recording: Recording,
    pub overloads: Vec<Overload>,
    /// Problem time simulated, s (short of `t_end` when halted).
    pub simulated: f64,
    pub steps: usize,
    pub rejected: usize,
    /// The shortest and longest step taken, problem time, s.
    pub h_min: f64,
    pub h_max: f64,
    /// Every located change of mode (comparator and relay flips, track-holds that hold or track
    /// again, integrator stops reached or left), in time order.
    pub events: Vec<Event>,
    /// When the modes chattered: the first time, s, and how many steps were finished without
    /// locating their changes.
    pub chattered: Option<(f64, usize)>,
    pub halted: bool,
    /// Set when the solution left any sane range (the run halts there).
    pub diverged: Option<Divergence>,
    /// Every amplifier's peak |output|, when the run was asked to keep them.
    pub peaks: Vec<crate::overload::Peak>,
}

/// Where a run's solution blew up.
#[derive(Debug, Clone, PartialEq)]
pub struct Divergence {
    /// Problem time, s.
    pub t: f64,
    /// The integrator whose output went beyond 10¹² machine units, or to NaN.
    pub component: String,
    pub value: f64,
}

/// A located change of mode: a comparator or relay flipped, a track-hold began to hold (−1) or
/// to track (+1), or an integrator reached or left a stop.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Problem time, s.
    pub t: f64,
    pub component: String,
    /// The switch's new value (±1) or the stop now held (−1 low, 0 free, +1 high).
    pub value: f64,
}
