//! A compiled input: which signal a block reads and the amplifier input gain it reads it
//! through. Below everything that evaluates (components, program, native code).

/// A compiled input: the index of the source signal and the amplifier input gain.
///
/// While a component is being built, `src` numbers the wires its builder read (in the order it
/// read them, [`crate::build::Ctx::wires`]); the machine then resolves each to the index of the
/// component it names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    pub src: u32,
    pub gain: f64,
}

impl Term {
    /// `gain · v[src]`.
    #[inline(always)]
    pub fn read(&self, v: &[f64]) -> f64 {
        self.gain * v[self.src as usize]
    }
}

/// Σ gᵢ·uᵢ over a list of compiled inputs, from the first term on (native code sums in the
/// same order, so both agree to the bit); 0 for no terms.
#[inline(always)]
pub fn sum(terms: &[Term], v: &[f64]) -> f64 {
    let Some((first, rest)) = terms.split_first() else { return 0.0 };
    let mut s = first.read(v);
    for t in rest {
        s += t.read(v);
    }
    s
}
