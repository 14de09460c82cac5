//! The recorder: pens sampled at fixed instants, in machine units; read in physical units.

use crate::overload::Overload;
use patchboard_patch::Pen;
use std::io::{self, Write};

/// What a run recorded.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Problem time of each sample, s.
    pub t: Vec<f64>,
    pub pens: Vec<Pen>,
    /// Per pen, the machine-unit value at each sample.
    pub traces: Vec<Vec<f64>>,
}

impl Recording {
    pub(crate) fn new(pens: Vec<Pen>) -> Self {
        let traces = vec![Vec::new(); pens.len()];
        Recording { t: Vec::new(), pens, traces }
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

    /// CSV: `t` then one column per pen in physical units, named by the pen id.
    pub fn write_csv(&self, mut w: impl Write) -> io::Result<()> {
        write!(w, "t")?;
        for p in &self.pens {
            write!(w, ",{}", p.id)?;
        }
        writeln!(w)?;
        let cols: Vec<Vec<f64>> = (0..self.pens.len()).map(|i| self.physical(i)).collect();
        for (k, t) in self.t.iter().enumerate() {
            write!(w, "{t}")?;
            for c in &cols {
                write!(w, ",{}", c[k])?;
            }
            writeln!(w)?;
        }
        Ok(())
    }
}

/// One whole run: the recording, the overload lamps, and how the solver fared.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    pub recording: Recording,
    pub overloads: Vec<Overload>,
    /// Problem time simulated, s (short of `t_end` when halted on overload).
    pub simulated: f64,
    pub steps: usize,
    pub rejected: usize,
    /// Comparator flips and stop contacts located by the adaptive method, in time order.
    pub events: Vec<Event>,
    pub halted: bool,
}

/// A located change of mode: a comparator flipped, or an integrator reached or left a stop.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// Problem time, s.
    pub t: f64,
    pub component: String,
    /// The comparator's new output (±1) or the stop now held (−1 low, 0 free, +1 high).
    pub value: f64,
}
