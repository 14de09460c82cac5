//! Rivals that are no rivals: explanations that move exactly the dials the leading effect
//! moves. On the machine they are the same change — a pot freed that a physical effect scales,
//! or another effect acting on the same pots as well — so there is no ambiguity to resolve;
//! the report names them beside the effect instead.

use crate::catalogue::Effect;
use crate::diagnosis::Finding;
use crate::model::SimError;
use crate::stages::{Explanation, Explored, Search};

/// How close a freed pot must come to the dial the leading effect sets, as a fraction of it,
/// to be the same change.
const SAME_DIAL: f64 = 0.02;

impl Search<'_> {
    /// The hypotheses of the ranking that move the very dials `lead` moves, to where it moves
    /// them: pots freed that land within 2 % of its dials, whatever their score (they pay for
    /// the search through the pots); another effect on the same pots only when it fits as well.
    /// Then, of those, the groups of pots.
    pub(crate) fn same_dials(
        &self,
        e: &Explored,
        x: &Explanation,
        lead: &Finding,
    ) -> Result<(Vec<String>, Vec<String>), SimError> {
        let mut dials: Vec<&str> = lead.pots.iter().map(|(id, _, _)| id.as_str()).collect();
        dials.sort_unstable();
        if dials.is_empty() {
            return Ok(Default::default());
        }
        let best = e.ranked.iter().find(|r| r.hypothesis.id == lead.hypothesis.id).map_or(f64::INFINITY, |r| r.fit.bic);
        let (mut same, mut groups) = (Vec::new(), Vec::new());
        for r in &e.ranked {
            if x.chosen.iter().any(|c| c.id == r.hypothesis.id) || r.hypothesis.id == lead.hypothesis.id {
                continue;
            }
            let ties = (r.fit.bic - best).abs() < self.opts.ambiguity;
            let theirs: Vec<String> = match &r.hypothesis.effect {
                Effect::Pots(_) => {
                    // The dials it moves: a pot that lands within 2 % of its own setting, or
                    // whose interval holds it, stays where it is — a group that frees one more
                    // pot than the lead and leaves it alone is the lead's change.
                    let stays = |p: &crate::catalogue::Param, v: f64, (lo, hi): (f64, f64)| {
                        (v - p.neutral).abs() <= SAME_DIAL * p.neutral.abs() || (lo <= p.neutral && p.neutral <= hi)
                    };
                    let params = r.hypothesis.params.iter().zip(&r.fit.values).zip(&r.fit.intervals);
                    let moved: Vec<(&str, f64)> = params
                        .filter(|((p, v), i)| !stays(p, **v, **i))
                        .map(|((p, v), _)| (p.input.as_str(), *v))
                        .collect();
                    let lands = !moved.is_empty()
                        && moved.iter().all(|(id, v)| {
                            lead.pots.iter().any(|(p, _, to)| p == id && (v - to).abs() <= SAME_DIAL * to.abs())
                        });
                    if !(lands || ties) {
                        continue;
                    }
                    moved.iter().map(|(id, _)| id.to_string()).collect()
                }
                _ if ties => self
                    .model_of(std::slice::from_ref(&r.hypothesis))
                    .and_then(|m| m.pots_moved(&r.fit.values))?
                    .into_iter()
                    .map(|(id, _, _)| id)
                    .collect(),
                _ => continue,
            };
            let mut theirs: Vec<&str> = theirs.iter().map(String::as_str).collect();
            theirs.sort_unstable();
            if theirs == dials {
                same.push(r.hypothesis.id.clone());
                if matches!(r.hypothesis.effect, Effect::Pots(_)) {
                    groups.push(r.hypothesis.id.clone());
                }
            }
        }
        Ok((same, groups))
    }
}
