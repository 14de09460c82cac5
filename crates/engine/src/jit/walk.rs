//! The walk that lays a program's numbers out for native code, block by block: each block
//! pushes the numbers its code reads, in the order it reads them, and hashes into the shape
//! whatever else its code depends on (which signals it reads, which options it has).

use crate::signal::Term;
use std::collections::hash_map::DefaultHasher;
use std::hash::Hash;

pub struct Walk {
    pub(crate) out: Vec<f64>,
    pub(crate) shape: DefaultHasher,
}

impl Walk {
    pub(crate) fn new() -> Walk {
        Walk { out: Vec::new(), shape: DefaultHasher::new() }
    }

    /// A number the code reads.
    pub fn push(&mut self, x: f64) {
        self.out.push(x);
    }

    /// Something the code depends on besides its numbers (an option, a slot, a count).
    pub fn shape(&mut self, what: impl Hash) {
        what.hash(&mut self.shape);
    }

    /// An input: which signal (shape) and its gain (a number).
    pub fn term(&mut self, t: &Term) {
        t.src.hash(&mut self.shape);
        self.out.push(t.gain);
    }

    pub fn terms(&mut self, ts: &[Term]) {
        ts.len().hash(&mut self.shape);
        for t in ts {
            self.term(t);
        }
    }

    /// The terms of −Σ gᵢ·uᵢ, as Σ (−gᵢ)·uᵢ: equal in IEEE arithmetic, whose rounding is
    /// symmetric about zero (only the sign of an exact zero can differ), and it needs no
    /// negation at the end.
    pub fn negated_terms(&mut self, ts: &[Term]) {
        ts.len().hash(&mut self.shape);
        for t in ts {
            t.src.hash(&mut self.shape);
            self.out.push(-t.gain);
        }
    }
}

/// A number the code need not read: +1 or −1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Unit {
    One,
    MinusOne,
    Other,
}

impl Unit {
    pub fn of(x: f64) -> Unit {
        if x == 1.0 {
            Unit::One
        } else if x == -1.0 {
            Unit::MinusOne
        } else {
            Unit::Other
        }
    }
}
