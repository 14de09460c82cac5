//! What a diagnosis is asked and what it finds: its options, the ranking, the effects found,
//! the verdict, and why nothing explains the recordings when nothing does. The stages that
//! produce them (`select.rs`, `stages.rs`, `judge.rs`) and the reports that write them out
//! (`report.rs`, `charts.rs`, `extended.rs`) all stand above this file.

use crate::calibration::Calibrated;
use crate::catalogue::{Catalogue, Effect, Hypothesis, Param};
use crate::colour::NoiseEstimate;
use crate::experiment::Experiment;
use crate::fit::Fit;
use crate::nuisance::Nuisances;
use crate::screen::Screen;
use patchboard_engine::PotMode;
use std::collections::BTreeMap;
use std::sync::Arc;

/// How a diagnosis runs.
pub struct Options<'a> {
    pub catalogue: Catalogue,
    pub pots: PotMode,
    pub nuisances: Nuisances,
    /// BIC improvement a hypothesis must bring to count (10: very strong evidence).
    pub threshold: f64,
    /// Hypotheses whose BIC lies within this of the best explain the data as well.
    pub ambiguity: f64,
    /// An effect whose share of the held-out gain is below this fraction of the noise is minor.
    pub minor: f64,
    /// How many pots the screen passes on to a proper fit (0: no screen).
    pub pots_fitted: usize,
    /// How wide the search looks.
    pub strategy: Strategy,
    /// Called as work is done: (steps done, steps in all, what).
    pub progress: &'a (dyn Fn(usize, usize, &str) + Sync),
}

/// How wide the search looks: how many candidates are refined, refitted and tried each round.
/// Each costs simulations; the defaults find every effect of the test and calibration sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Strategy {
    /// Single hypotheses of the catalogue (the best by their scan) refined by
    /// Levenberg–Marquardt…
    pub refined: usize,
    /// …and pots or groups of pots (whose scan already holds the screen's Gauss–Newton point).
    pub refined_pots: usize,
    /// How many of the ranking are refitted when it is scored again under other nuisances (the
    /// rest are scored where they were fitted).
    pub rescored: usize,
    /// How many of the best-scored hypotheses are fitted with the effects already chosen, each
    /// round.
    pub greedy: usize,
    /// At most this many effects in an explanation.
    pub max_effects: usize,
}

impl Default for Strategy {
    fn default() -> Self {
        Strategy { refined: 5, refined_pots: 3, rescored: 3, greedy: 4, max_effects: 4 }
    }
}

impl Options<'_> {
    pub const THRESHOLD: f64 = 10.0;
    pub const AMBIGUITY: f64 = 6.0;
    /// Chosen by measurement (docs/diagnosis.md, "How the defaults and the minor fraction
    /// were chosen"): the smallest physical effects hidden in the calibration and test sets
    /// bought 0.23 σ of held-out error and more; an effect below 0.15 σ lowers the held-out RMS
    /// by about 1 %: a recalibration, not a cause.
    pub const MINOR: f64 = 0.15;
    /// Pots the screen passes on to a proper fit, by default.
    pub const POTS_FITTED: usize = 3;

    /// Every option out of its range, at once: each named, with its value and what it may be.
    pub fn check(&self) -> Result<(), String> {
        let mut wrong = Vec::new();
        let mut number = |name: &str, v: f64, ok: bool, what: &str, default: f64| {
            if !ok {
                wrong.push(format!("`{name}` = {v}: {what} (the default is {default})"));
            }
        };
        let t = self.threshold;
        number("threshold", t, t.is_finite() && t > 0.0, "a fall of BIC, a number above 0", Self::THRESHOLD);
        let a = self.ambiguity;
        number("ambiguity", a, a.is_finite() && a >= 0.0, "a width of BIC, a number from 0", Self::AMBIGUITY);
        let m = self.minor;
        number("minor", m, m.is_finite() && m >= 0.0, "a share of the noise, a number from 0", Self::MINOR);
        let d = Strategy::default();
        let counts = [
            ("pots_fitted (--pots-fitted)", self.pots_fitted, 0, Self::POTS_FITTED),
            ("strategy.refined", self.strategy.refined, 0, d.refined),
            ("strategy.refined_pots", self.strategy.refined_pots, 0, d.refined_pots),
            ("strategy.rescored", self.strategy.rescored, 0, d.rescored),
            ("strategy.greedy", self.strategy.greedy, 1, d.greedy),
            ("strategy.max_effects", self.strategy.max_effects, 1, d.max_effects),
        ];
        for (name, v, least, default) in counts {
            if !(least..=Self::MOST_COUNTED).contains(&v) {
                wrong.push(format!(
                    "`{name}` = {v}: a count from {least} to {} (the default is {default})",
                    Self::MOST_COUNTED
                ));
            }
        }
        if wrong.is_empty() {
            Ok(())
        } else {
            Err(wrong.join("; "))
        }
    }

    /// The most any count of the strategy may be: each costs simulations of the whole set.
    pub const MOST_COUNTED: usize = 64;
}

#[derive(Debug, Clone, PartialEq, Eq, Copy)]
pub enum Verdict {
    Discrepancy,
    Consistent,
    Ambiguous,
    /// The catalogue lacks the cause: a systematic residual remains, or nothing found predicts
    /// the held-out runs better.
    Unexplained,
}

impl Verdict {
    pub fn as_str(&self) -> &'static str {
        match self {
            Verdict::Discrepancy => "discrepancy",
            Verdict::Consistent => "consistent",
            Verdict::Ambiguous => "ambiguous",
            Verdict::Unexplained => "not explained",
        }
    }
}

/// One line of the ranking: a hypothesis fitted alone.
#[derive(Debug, Clone)]
pub struct Ranked {
    pub hypothesis: Arc<Hypothesis>,
    pub fit: Fit,
    pub delta_bic: f64,
    /// Mean over channels of the held-out RMS error (linearised leave-one-run-out).
    pub holdout: f64,
}

impl Ranked {
    /// Whether the fit cannot be told from the hypothesis's absence: every parameter at its
    /// neutral value, or with an interval that holds it (one spanning the range does; one
    /// not computed, NaN for a hypothesis only scanned, holds nothing).
    pub fn at_neutral(&self) -> bool {
        let params = self.hypothesis.params.iter().zip(&self.fit.values).zip(&self.fit.intervals);
        params.into_iter().all(|((p, v), (lo, hi))| {
            let span = (p.hi - p.lo).abs().max(1e-300);
            (v - p.neutral).abs() <= 1e-9 * span || (*lo <= p.neutral && p.neutral <= *hi)
        })
    }
}

/// An effect found, with its values from the joint fit and its share of the gain.
#[derive(Debug, Clone)]
pub struct Finding {
    pub hypothesis: Arc<Hypothesis>,
    pub values: Vec<f64>,
    pub intervals: Vec<(f64, f64)>,
    /// What it removed from the held-out error (mean over channels) when it was added, as
    /// √(before² − after²) — the RMS of the structure it explains — in units of the noise (σ
    /// averaged over channels).
    pub share: f64,
    /// The held-out error per channel once it (and those before it) is in.
    pub holdout: BTreeMap<String, f64>,
    /// The pots it moves (a mod's physics, or the dials it frees): (id, as set, as fitted).
    pub pots: Vec<(String, f64, f64)>,
    /// For each dial it frees, the pots that act on these recordings alike (the screen's).
    pub alike: BTreeMap<String, Vec<(String, f64)>>,
    /// Hypotheses that move exactly the same dials (the pots this effect scales, freed; or
    /// another effect on them that fits as well): the same change on the machine, so no
    /// ambiguity to resolve.
    pub same_dials: Vec<String>,
    /// Of those, the groups of pots: they free these dials and others that stay at their
    /// settings.
    pub same_groups: Vec<String>,
}

impl Finding {
    pub fn params(&self) -> impl Iterator<Item = (&Param, f64, (f64, f64))> {
        self.hypothesis.params.iter().zip(&self.values).zip(&self.intervals).map(|((p, v), i)| (p, *v, *i))
    }
}

#[derive(Debug, Clone)]
pub struct Diagnosis {
    pub verdict: Verdict,
    /// The effects that matter, largest first.
    pub causes: Vec<Finding>,
    /// Effects statistically clear but small against the noise: a small recalibration.
    pub minor: Vec<Finding>,
    /// Causes and minor effects fitted together.
    pub extended: Fit,
    pub baseline: Fit,
    pub ambiguous_with: Vec<String>,
    pub experiment: Option<Experiment>,
    pub ranking: Vec<Ranked>,
    pub screen: Screen,
    pub baseline_holdout: BTreeMap<String, f64>,
    pub extended_holdout: BTreeMap<String, f64>,
    /// Fractional fall of the held-out error (mean over channels).
    pub gain: f64,
    /// Set when the extended patch still leaves more than noise: the fit is partial.
    pub partial: Option<String>,
    /// Set when the catalogue does not explain the recordings: why, and the nearest candidates.
    pub unexplained: Option<Unexplained>,
    /// The effects' parameters fitted on an end of their declared range, in words.
    pub at_bound: Vec<String>,
    /// Dials that disagree with their own expression and could explain the misfit alone:
    /// (pot, dial, expression); empty with computed pots.
    pub disagreeing: Vec<(String, f64, f64)>,
    /// The runs fitted (the estimation runs), in the order of the nuisances found per run.
    pub fitted: Vec<String>,
    /// Noise per channel, full scales: what every share and the verdict are judged against.
    pub noise: BTreeMap<String, f64>,
    /// How each channel's noise was estimated (white, or the coloured residual the model's
    /// signals do not predict).
    pub noise_estimates: BTreeMap<String, NoiseEstimate>,
    pub nuisances: Nuisances,
    /// Simulations of the whole set the diagnosis took.
    pub simulations: f64,
    /// How the Jacobians at the optima were taken (exactly, or by differences and why).
    pub jacobians: crate::model::Jacobians,
    /// The running count after each stage: (stage, simulations of the set so far).
    pub costs: Vec<(String, f64)>,
    /// The hypotheses of the extended patch, in the order of `extended.values`.
    pub extended_hypotheses: Vec<Arc<Hypothesis>>,
    /// Hypotheses or combinations left out, and why (the patch refused their values).
    pub skipped: Vec<String>,
    /// Values the patch refused inside a hypothesis's range, so the fit kept to the rest of
    /// it: (the hypotheses, the first such values and why).
    pub refused: Vec<(String, String)>,
    /// The criteria it was held to: the BIC an effect must gain, and the share of the noise
    /// (held-out) below which an effect is minor.
    pub threshold: f64,
    /// In units of the noise (σ averaged over channels).
    pub minor_share: f64,
    /// The pots of the patch as it is (the dials on the machine, not those a hypothesis adds).
    pub dials: Vec<String>,
    /// Whether the errors called held out are (two runs or more); with one run they are the
    /// in-sample errors.
    pub held_out: bool,
    /// The runs the fit never saw, on which the held-out errors are judged (empty: each run
    /// held out in turn from the others).
    pub validation: Vec<String>,
    /// The calibration of the patch's uncertain constants and initial states, when it declares
    /// any.
    pub calibrated: Option<Calibrated>,
    /// Each channel's full scale, physical units (for errors in the pens' units).
    pub scales: BTreeMap<String, f64>,
    /// Which number each pot used: its dial or its expression.
    pub pots: PotMode,
    /// The ranked explanations better than the verdict's first cause that it does not name,
    /// and why not: (hypothesis, the criterion it failed).
    pub passed_over: Vec<(String, String)>,
    /// The nuisances found beyond what a rig plausibly carries (they may absorb physics), in
    /// words.
    pub implausible: Vec<String>,
}

impl Diagnosis {
    /// Whether every cause is the recording's (a lag on its channels), none the patch's: the
    /// patch itself explains the recordings once they are read through those.
    pub fn measurement_only(&self) -> bool {
        self.verdict == Verdict::Discrepancy
            && self.causes.iter().all(|f| f.hypothesis.is_measurement())
            && !self.causes.is_empty()
    }

    /// Causes, then minor effects, as the extended patch has them.
    pub fn effects(&self) -> impl Iterator<Item = &Finding> {
        self.causes.iter().chain(&self.minor)
    }

    /// The dials worth reading on the machine: those the effects free or move (of the patch as
    /// it is, not the pots a hypothesis adds), those of the
    /// explanations that fit as well, and the pots that act alike with any of them on these
    /// recordings (the screen's); in that order, each once.
    pub fn suspect_pots(&self) -> Vec<String> {
        let mut named: Vec<&str> = self
            .effects()
            .flat_map(|f| f.pots.iter().map(|(id, _, _)| id.as_str()))
            .filter(|id| self.dials.iter().any(|d| d == id))
            .collect();
        for id in &self.ambiguous_with {
            if let Some(r) = self.ranking.iter().find(|r| r.hypothesis.id == *id) {
                if let Effect::Pots(ids) = &r.hypothesis.effect {
                    named.extend(ids.iter().map(String::as_str));
                }
            }
        }
        let alike = named.clone().into_iter().flat_map(|id| {
            self.screen
                .singles
                .iter()
                .filter(move |s| s.pot == id)
                .flat_map(|s| s.alike.iter().map(|(p, _)| p.as_str()))
        });
        // Among them, a dial that disagrees with its own expression and could explain the
        // misfit comes first: of pots that act alike, the one known to be set otherwise is the
        // suspect (the sort is stable: the rest keep their order).
        let mut out: Vec<String> = Vec::new();
        for id in named.iter().copied().chain(alike) {
            if !out.iter().any(|p| p == id) {
                out.push(id.to_string());
            }
        }
        out.sort_by_key(|p| !self.disagreeing.iter().any(|(id, _, _)| id == p));
        out
    }
}

/// Why the catalogue does not explain the recordings, and what it came nearest with.
#[derive(Debug, Clone, PartialEq)]
pub struct Unexplained {
    /// The channel whose residual stands most above its noise.
    pub channel: String,
    /// Its RMS residual and noise, fractions of full scale.
    pub left: f64,
    pub noise: f64,
    /// The phase of the runs the residual concentrates in, with its RMS there.
    pub phase: Option<(String, f64)>,
    /// Its lag-1 autocorrelation.
    pub autocorrelation: f64,
    /// The explanations that came nearest: the effects found, then the best of the ranking.
    pub candidates: Vec<String>,
    /// In words, why the verdict is not a finding.
    pub reason: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options(progress: &(dyn Fn(usize, usize, &str) + Sync)) -> Options<'_> {
        Options {
            catalogue: Catalogue::default(),
            pots: PotMode::Settings,
            nuisances: Nuisances::default(),
            threshold: Options::THRESHOLD,
            ambiguity: Options::AMBIGUITY,
            minor: Options::MINOR,
            pots_fitted: Options::POTS_FITTED,
            strategy: Strategy::default(),
            progress,
        }
    }

    #[test]
    fn the_defaults_pass_and_every_option_out_of_range_is_named_at_once() {
        let quiet = |_: usize, _: usize, _: &str| {};
        assert_eq!(options(&quiet).check(), Ok(()));
        let bad = Options {
            threshold: 0.0,
            minor: f64::NAN,
            pots_fitted: 1000,
            strategy: Strategy { max_effects: 0, ..Strategy::default() },
            ..options(&quiet)
        };
        let e = bad.check().expect_err("out of range");
        assert_eq!(
            e,
            "`threshold` = 0: a fall of BIC, a number above 0 (the default is 10); \
             `minor` = NaN: a share of the noise, a number from 0 (the default is 0.15); \
             `pots_fitted (--pots-fitted)` = 1000: a count from 0 to 64 (the default is 3); \
             `strategy.max_effects` = 0: a count from 1 to 64 (the default is 4)"
        );
    }
}
