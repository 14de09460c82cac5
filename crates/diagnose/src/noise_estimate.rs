//! What a channel's noise was judged to be and how (`colour.rs` judges it): the estimate, its
//! words for a report, and what a sample is worth as evidence under it.

use std::collections::BTreeMap;

/// How many times what the fitted model leaves the second differences must read before they
/// are taken for the signal itself rather than the noise (`reads_signal`).
pub const FAST: f64 = 1.5;

/// Whether second differences reading `white` read the signal itself (it moves fast against its
/// sampling) rather than the noise, the fitted model leaving `residual`. (Fitted to noise alone,
/// the residual scatters about the white estimate by a few per cent: that is not this.)
pub(crate) fn reads_signal(white: f64, residual: f64) -> bool {
    white > FAST * residual
}

/// Which estimate of a channel's noise the verdict is judged against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum NoiseSource {
    /// The residual is white: second differences of the recording.
    White,
    /// The residual is coloured: its part the model's signals do not predict.
    Coloured,
    /// The residual is coloured, but too short for the test against the model's signals (ten
    /// samples a regressor): judged against the white estimate, as before `colour.rs` judged any.
    Untested,
    /// The residual is white and well below what the second differences say the noise is: they
    /// read the signal itself, which moves fast against its sampling (a resonance a few
    /// samples a period), so the noise is at most what the fitted model leaves.
    Residual,
}

impl NoiseSource {
    pub fn as_str(&self) -> &'static str {
        match self {
            NoiseSource::White => "white",
            NoiseSource::Coloured => "coloured",
            NoiseSource::Untested => "untested",
            NoiseSource::Residual => "residual",
        }
    }
}

/// One channel's noise, as judged from the recording and the fitted model's residual.
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseEstimate {
    /// From second differences (fractions of full scale).
    pub white: f64,
    /// The AR order of the residual (0: white).
    pub order: usize,
    /// Its coefficients a₁ … aₚ.
    pub ar: Vec<f64>,
    /// The residual's RMS (fractions of full scale).
    pub residual: f64,
    /// The RMS of the part the model's signals predict (0 when the test does not find it).
    pub predictable: f64,
    /// The independence test: z-score of the explained sum of squares (NaN when there were too
    /// few samples for it).
    pub z: f64,
    pub source: NoiseSource,
    /// The noise judged against: `white`, or the unpredictable residual's RMS.
    pub used: f64,
    /// The lag-1 autocorrelation of that noise (0 when white).
    pub rho: f64,
    /// Another fit that left less on the channel than the noise would be judged (what it was,
    /// the RMS it left): the noise is at most that, and judged so.
    pub bounded_by: Option<(String, f64)>,
}

/// How much a sample of the recordings is worth as evidence, against the white noise a BIC
/// assumes: for noise of lag-1 autocorrelation ρ, two explanations whose predictions differ
/// slowly are told apart as by N·(1 − ρ)/(1 + ρ) independent samples, not N (the same factor
/// that widens the intervals). The mean over the channels, 1 for a white one.
pub fn evidence_scale(estimates: &BTreeMap<String, NoiseEstimate>) -> f64 {
    if estimates.is_empty() {
        return 1.0;
    }
    let factor = |n: &NoiseEstimate| match n.source {
        NoiseSource::White | NoiseSource::Untested | NoiseSource::Residual => 1.0,
        NoiseSource::Coloured => {
            let rho = n.rho.clamp(0.0, 0.999);
            (1.0 - rho) / (1.0 + rho)
        }
    };
    estimates.values().map(factor).sum::<f64>() / estimates.len() as f64
}

impl NoiseEstimate {
    /// Held to what another fit left on the channel (`what`, RMS `left`): the noise is what
    /// every model leaves at least, so where this one's residual would be judged noise beyond
    /// that, the excess is the model's error, not noise. (Within a per cent, it is the same fit
    /// read again: nothing to say.)
    pub fn at_most(&mut self, what: &str, left: f64) {
        if left < 0.99 * self.used {
            self.used = left;
            self.bounded_by = Some((what.to_string(), left));
        }
    }

    /// How the estimate was made, in words.
    pub fn describe(&self) -> String {
        let told = self.told();
        match &self.bounded_by {
            Some((what, left)) => format!(
                "{told}; but {what} leaves only {:.2} % on it, and no noise is larger than what a fit leaves: judged against that",
                100.0 * left
            ),
            None => told,
        }
    }

    fn told(&self) -> String {
        let pct = |x: f64| format!("{:.2} %", 100.0 * x);
        match self.source {
            NoiseSource::White => format!("white, from second differences ({})", pct(self.white)),
            NoiseSource::Residual => format!(
                "white, at most the residual the model leaves ({}): second differences ({}) read the signal itself, which moves fast against its sampling",
                pct(self.used),
                pct(self.white)
            ),
            NoiseSource::Untested => format!(
                "the residual is AR({}) but too short to test against the model's signals: judged against the white estimate ({}), which may read slow noise as structure",
                self.order,
                pct(self.white)
            ),
            NoiseSource::Coloured if self.predictable == 0.0 => format!(
                "coloured: the residual (AR({}), {} RMS) is independent of the model's signals (z = {:.1}), so all of it is noise; {}",
                self.order,
                pct(self.residual),
                self.z,
                self.white_part()
            ),
            NoiseSource::Coloured => format!(
                "coloured: the model's signals predict {} of the residual's {} RMS (z = {:.1}), model error; the rest, {} (AR({})), is the noise; {}",
                pct(self.predictable),
                pct(self.residual),
                self.z,
                pct(self.used),
                self.order,
                self.white_part()
            ),
        }
    }

    /// What the second differences said, and whether it counted as a floor.
    fn white_part(&self) -> String {
        if reads_signal(self.white, self.residual) {
            format!(
                "second differences ({:.2} %) read the signal itself, which moves fast against its sampling: no floor",
                100.0 * self.white
            )
        } else {
            format!("white part {:.2} %", 100.0 * self.white)
        }
    }
}
