//! The catalogue: what could be wrong, as data.
//!
//! A *hypothesis* is a patch modification whose free parameters are run inputs declaring
//! `range: [lo, hi]` and `neutral:` (the value at which the mod leaves the patch as it is),
//! with a `title` and a one-sentence `physics:`. `Catalogue::load` reads every such mod in a
//! directory. Three kinds serve any patch and are built in: a first-order lag on every recorded
//! channel (the recorder), a lag on one channel (one slow transducer), and pots whose dials are
//! free (one mis-set pot, or two or three mis-set together, screened over every pot of the
//! patch). Nothing here knows any
//! particular system.

use patchboard_patch::{Diagnostic, Diagnostics, Location, ModFile};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A free parameter of a hypothesis.
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// The name a report gives it (`c`).
    pub symbol: String,
    /// The run input (or pot) it sets; empty for a lag, which acts on the recording.
    pub input: String,
    pub unit: String,
    pub lo: f64,
    pub hi: f64,
    /// The value at which the hypothesis leaves the patch as it is.
    pub neutral: f64,
}

impl Param {
    /// Whether `v` sits on an end of the range (within a thousandth of it) and away from the
    /// neutral value: the fit may want more than the range allows.
    pub fn on_end(&self, v: f64) -> bool {
        let span = (self.hi - self.lo).abs().max(1e-300);
        let on = (v - self.lo).abs() <= 1e-3 * span || (self.hi - v).abs() <= 1e-3 * span;
        on && (v - self.neutral).abs() > 1e-3 * span
    }
}

/// What a hypothesis changes.
#[derive(Debug, Clone, PartialEq)]
pub enum Effect {
    /// A modification of the patch.
    Mod(Arc<ModFile>),
    /// A first-order lag τ·ẏ + y = u on one recorded channel, or on every one (`None`).
    Lag(Option<String>),
    /// Pots whose dials are free (one, or a few mis-set together): each parameter's input is
    /// a pot id.
    Pots(Vec<String>),
}

/// One suspected effect.
#[derive(Debug, Clone, PartialEq)]
pub struct Hypothesis {
    pub id: String,
    pub title: String,
    pub physics: String,
    pub effect: Effect,
    pub params: Vec<Param>,
    /// What the information criterion charges for having picked it among many alike: 2·ln of
    /// the number of alternatives (the extended BIC of Chen & Chen, 2008). 0 for the
    /// catalogue's and the built-in hypotheses, each a considered idea; a pot freed is one of
    /// P dials, a group of k one of C(P, k), and the search through them would otherwise find a
    /// group that fits the noise.
    pub prior: f64,
}

/// 2·ln C(n, k): the extended BIC's charge for a choice of k among n.
pub fn choice_prior(n: usize, k: usize) -> f64 {
    if k > n {
        return 0.0;
    }
    2.0 * (0..k).map(|i| ((n - i) as f64 / (i + 1) as f64).ln()).sum::<f64>()
}

impl Hypothesis {
    /// The same hypothesis, charged for being one of the groups of its size among `n` pots.
    pub fn among(mut self, n: usize) -> Hypothesis {
        self.prior = choice_prior(n, self.params.len());
        self
    }

    /// Whether it acts on the recording rather than on the patch (no simulation needed).
    pub fn is_measurement(&self) -> bool {
        matches!(self.effect, Effect::Lag(_))
    }

    /// A lag on every recorded channel.
    pub fn recorder_lag() -> Hypothesis {
        Hypothesis {
            id: "recorder_lag".into(),
            title: "recorder lag τ on every channel".into(),
            physics: "the recording equipment smooths and delays everything it records".into(),
            effect: Effect::Lag(None),
            params: vec![lag_param()],
            prior: 0.0,
        }
    }

    /// A lag hypothesis fitted up to `hi` seconds (the built-in lags: [`lag_limit`]).
    pub fn lag_up_to(mut self, hi: f64) -> Hypothesis {
        if self.is_measurement() {
            self.params.iter_mut().for_each(|p| p.hi = hi);
        }
        self
    }

    /// A lag on one channel: one slow transducer.
    pub fn channel_lag(channel: &str) -> Hypothesis {
        Hypothesis {
            id: format!("lag_{channel}"),
            title: format!("lag τ on the `{channel}` channel alone"),
            physics: format!("the `{channel}` transducer or its amplifier is slower than the others"),
            effect: Effect::Lag(Some(channel.to_string())),
            params: vec![lag_param()],
            prior: 0.0,
        }
    }

    /// Pot `id`'s dial free around its setting `s` (within [0, 1]).
    pub fn pot(id: &str, s: f64) -> Hypothesis {
        Hypothesis::pots(&[(id, s)])
    }

    /// Several pots mis-set together (`pots_<id>_<id>…`), each dial free.
    pub fn pots(pots: &[(&str, f64)]) -> Hypothesis {
        let ids: Vec<&str> = pots.iter().map(|(id, _)| *id).collect();
        let (id, title, physics) = match ids.as_slice() {
            [one] => (
                format!("pot_{one}"),
                format!("pot {one} set otherwise than its dial says"),
                format!("pot {one} is mis-set, or its expression was computed wrongly"),
            ),
            _ => (
                format!("pots_{}", ids.join("_")),
                format!("pots {} set otherwise than their dials say", ids.join(", ")),
                format!("pots {} are mis-set together, or their expressions share a mistake", ids.join(", ")),
            ),
        };
        Hypothesis {
            id,
            title,
            physics,
            effect: Effect::Pots(ids.iter().map(|s| s.to_string()).collect()),
            params: pots.iter().map(|(id, s)| pot_param(id, *s)).collect(),
            prior: 0.0,
        }
    }
}

/// A pot's dial: from 0 to three times its setting (at most 1), or 0.1 for a pot set at 0.
pub fn pot_param(id: &str, s: f64) -> Param {
    let hi = if s > 0.0 { (3.0 * s).min(1.0) } else { 0.1 };
    Param { symbol: id.to_string(), input: id.to_string(), unit: "1".into(), lo: 0.0, hi: hi.max(s), neutral: s }
}

fn lag_param() -> Param {
    Param { symbol: "tau".into(), input: String::new(), unit: "s".into(), lo: 0.0, hi: 0.5, neutral: 0.0 }
}

/// The longest lag the built-in lags are fitted to, s, for runs of which the shortest lasts
/// `shortest` s: half a second, or a fiftieth of that run where that is longer (a transducer
/// of a slow plant may lag by seconds; a lag near a run's own length is no lag of the reading
/// but the plant's own slowness).
pub fn lag_limit(shortest: f64) -> f64 {
    (shortest / 50.0).max(0.5)
}

/// The hypotheses of a catalogue directory.
#[derive(Debug, Clone, Default)]
pub struct Catalogue {
    pub hypotheses: Vec<Arc<Hypothesis>>,
}

impl Catalogue {
    /// The catalogue `dir` names, which must be there; without one, `hypotheses/` beside
    /// `patch`, or, where there is none, no hypothesis of its own (the built-in lags and the
    /// patch's pots are then the whole catalogue) and the place looked in, to say so.
    pub fn for_patch(dir: Option<&Path>, patch: &Path) -> Result<(Catalogue, Option<PathBuf>), Diagnostics> {
        if let Some(dir) = dir {
            return Ok((Catalogue::load(dir)?, None));
        }
        let beside = patch.parent().unwrap_or(Path::new(".")).join("hypotheses");
        match beside.exists() {
            true => Ok((Catalogue::load(&beside)?, None)),
            false => Ok((Catalogue::default(), Some(beside))),
        }
    }

    /// Every `*.yaml` in `dir`, each a hypothesis mod; every malformed one is reported.
    pub fn load(dir: &Path) -> Result<Catalogue, Diagnostics> {
        let here = Location::file(dir);
        let entries = std::fs::read_dir(dir).map_err(|e| {
            Diagnostic::new(here, format!("cannot read the catalogue directory: {e}"))
                .help("name it with --catalogue DIR (default: hypotheses/ beside the patch)")
        })?;
        let mut files: Vec<_> = entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "yaml" || x == "yml"))
            .collect();
        files.sort();
        let mut diags = Diagnostics::default();
        let mut hypotheses: Vec<Arc<Hypothesis>> = Vec::new();
        for f in files {
            match read_hypothesis(&f) {
                Ok(h) if hypotheses.iter().any(|o| o.id == h.id) => diags
                    .push(Diagnostic::new(Location::file_start(&f), format!("two hypotheses are named `{}`", h.id))),
                Ok(h) => hypotheses.push(Arc::new(h)),
                Err(d) => diags.extend(d),
            }
        }
        // A directory with no mod in it leaves the built-ins (lags, pots): a first look at a
        // system whose physics nobody has written down yet.
        diags.into_result(Catalogue { hypotheses })
    }
}

fn read_hypothesis(path: &Path) -> Result<Hypothesis, Diagnostics> {
    let m = ModFile::load(path)?;
    let mut diags = Diagnostics::default();
    // The inputs' mistakes are collected with the rest (a missing `physics:` too), not alone.
    let (inputs, read) = match m.inputs() {
        Ok(inputs) => (inputs, true),
        Err(d) => {
            diags.extend(d);
            (Vec::new(), false)
        }
    };
    let mut params = Vec::new();
    for i in &inputs {
        match (i.range, i.neutral) {
            (Some((lo, hi)), Some(neutral)) => params.push(Param {
                symbol: i.symbol.clone().unwrap_or_else(|| i.name.clone()),
                input: i.name.clone(),
                unit: i.unit.clone().unwrap_or_default(),
                lo,
                hi,
                neutral,
            }),
            (Some(_), None) | (None, Some(_)) => diags.push(
                Diagnostic::new(
                    i.location.clone(),
                    format!("run input `{}` declares only one of `range` and `neutral`", i.name),
                )
                .help("a hypothesis's parameter declares both: `{default: 0, range: [0, 1e5], neutral: 0}`"),
            ),
            (None, None) => {}
        }
    }
    if read && params.is_empty() {
        diags.push(
            Diagnostic::new(m.location_of("inputs"), "this mod frees no parameter: no run input declares `range` and `neutral`")
                .help("a hypothesis mod declares its parameter, e.g. `inputs: {c: {default: 0, range: [0, 2e5], neutral: 0}}`"),
        );
    }
    let physics = m.physics.clone().unwrap_or_default();
    if physics.trim().is_empty() {
        diags.push(
            Diagnostic::new(m.location_of("mod"), "a hypothesis needs `physics:`, one sentence on what it stands for")
                .help("e.g. `physics: \"the bearing wears, so the shaft turns against a larger torque\"`"),
        );
    }
    let id = path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    diags.into_result(Hypothesis {
        title: m.title.clone().unwrap_or_else(|| id.clone()),
        id,
        physics,
        effect: Effect::Mod(Arc::new(m)),
        params,
        prior: 0.0,
    })
}

#[cfg(test)]
mod tests {
    use super::Param;

    #[test]
    fn a_value_on_an_end_of_its_range_away_from_neutral_is_marked() {
        let p = Param { symbol: "share".into(), input: "x".into(), unit: "1".into(), lo: 0.0, hi: 1.0, neutral: 0.0 };
        assert!(p.on_end(1.0) && p.on_end(0.9995), "the top end, within a thousandth of the range");
        assert!(!p.on_end(0.0), "the bottom end is the neutral value: the effect absent");
        assert!(!p.on_end(0.5) && !p.on_end(0.998));
        let q = Param { neutral: 1.0, ..p };
        assert!(q.on_end(0.0) && !q.on_end(1.0));
    }
}
