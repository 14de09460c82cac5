//! The walk that lays a program's numbers out for native code, block by block: each block
//! pushes the numbers its code reads, in the order it reads them, and hashes into the shape
//! whatever else its code depends on (which signals it reads, which options it has).

use crate::signal::Term;
use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};

pub struct Walk {
    pub(crate) out: Vec<f64>,
    pub(crate) shape: Shape,
}

/// What the code depends on besides its numbers, as it is hashed: the hash to look code up by,
/// and every byte hashed, to tell two shapes apart exactly where their hashes meet (code is
/// shared by every machine of the process, `jit::Codes`).
#[derive(Default)]
pub(crate) struct Shape {
    hash: DefaultHasher,
    pub(crate) bytes: Vec<u8>,
}

impl Hasher for Shape {
    fn write(&mut self, bytes: &[u8]) {
        self.hash.write(bytes);
        self.bytes.extend_from_slice(bytes);
    }
    fn finish(&self) -> u64 {
        self.hash.finish()
    }
}

impl Walk {
    pub(crate) fn new() -> Walk {
        Walk { out: Vec::new(), shape: Shape::default() }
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
