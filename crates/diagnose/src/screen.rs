//! Which pots are off: every pot of the patch screened at the cost of one simulation of the
//! set with the sensitivities to all of them (chained through the blocks: on Figure 4's 33
//! pots about 18 runs' worth), or of one simulation each where the engine takes none.
//!
//! For pot a at setting s, its sensitivity J_a = ∂r/∂s (nuisances solved at every s, so a pot
//! that only shifts a channel counts for nothing; where the engine takes no derivative along
//! it, (r(s + δ) − r(s))/δ at 1 % of the dial) predicts the best change by a
//! Gauss–Newton step: alone, the misfit falls by (J_aᵀr)²/(J_aᵀJ_a) at s − J_aᵀr/(J_aᵀJ_a)
//! (the step clipped to the dial's range). Pots mis-set together — two computed from one wrong
//! expression, say — can each look harmless alone and explain everything together: with
//! G = JᵀJ and b = Jᵀr over every pot, a set S falls by b_Sᵀ·G_S⁻¹·b_S at s_S − G_S⁻¹·b_S, so
//! every pair and every triple is tried from G without one more simulation. The strongest
//! single pots, pairs and triples are then fitted properly, as hypotheses beside the others.

use crate::catalogue::{pot_param, Hypothesis};
use crate::dials::Dials;
use crate::fit::Fit;
use crate::jacobian::Columns;
use crate::model::{Model, SimError};
use crate::nuisance::Context;
use nalgebra::{DMatrix, DVector};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::sync::Arc;

/// One pot's screen.
#[derive(Debug, Clone, PartialEq)]
pub struct Screened {
    pub pot: String,
    pub setting: f64,
    /// The fall of the sum of squared residuals one Gauss–Newton step predicts.
    pub drop: f64,
    /// Where that step lands.
    pub wanted: f64,
    /// The pots that act on these recordings as this one does: (id, correlation of their
    /// sensitivities), at least [`ALIKE`], the closest first. Any of them may be the one off.
    pub alike: Vec<(String, f64)>,
}

/// Sensitivities correlated this closely (|cos| between the columns) cannot be told apart by
/// these recordings at any noise a rig gives: at 0.98 a 1 % change of one pot is matched by
/// the other to 0.2 % of its effect.
pub const ALIKE: f64 = 0.98;

/// Pots freed together: (id, setting) each, where the step lands, the fall it predicts, and
/// the fall the best of its sets of one pot fewer predicts (what each member must add to).
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    pub pots: Vec<(String, f64)>,
    pub wanted: Vec<f64>,
    pub drop: f64,
    pub fewer: f64,
}

impl Group {
    pub fn hypothesis(&self) -> Hypothesis {
        let pots: Vec<(&str, f64)> = self.pots.iter().map(|(id, s)| (id.as_str(), *s)).collect();
        Hypothesis::pots(&pots)
    }
}

/// The screen: single pots, strongest first, and the strongest pairs and triples; the pots
/// whose sensitivity was a difference of runs, by why the engine took none.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Screen {
    pub singles: Vec<Screened>,
    pub pairs: Vec<Group>,
    pub triples: Vec<Group>,
    pub differenced: BTreeMap<String, Vec<String>>,
    /// The pots not screened, by why ([`crate::dials`]): no dial turned once for the set.
    pub left_out: BTreeMap<String, Vec<String>>,
}

/// Groups are formed from at most this many pots (the strongest alone): 64 make 41 664 triples.
const POOL: usize = 64;
/// Sensitivities kept for the groups: at most this many numbers (400 MB).
const KEPT: usize = 50_000_000;
/// How many of the best pairs and triples are kept.
const KEEP: usize = 3;

/// Screens every pot of `base` that is a dial of the set (`dials`, [`crate::dials::dials`])
/// against the baseline fit.
pub fn screen(base: &Model, ctx: Context, baseline: &Fit, dials: &Dials) -> Result<Screen, SimError> {
    let (pots, left_out) = (&dials.free, dials.left_out.clone());
    let r0 = &baseline.r;
    // A run the sensitivities fail on (the same run as the baseline's, so it should not)
    // leaves every pot to its difference, as a pot whose difference fails is left out.
    let exact = exact(base, ctx, baseline, pots).unwrap_or_else(|e| vec![Err(e.to_string()); pots.len()]);
    let mut differenced = BTreeMap::<String, Vec<String>>::new();
    for ((id, _), why) in pots.iter().zip(&exact) {
        if let Err(why) = why {
            differenced.entry(why.clone()).or_default().push(id.clone());
        }
    }
    let mut columns: Vec<(Screened, DVector<f64>)> = pots
        .par_iter()
        .zip(exact)
        .filter_map(|((id, s), exact)| {
            let j = match exact {
                Ok(j) => j,
                Err(_) => difference(base, ctx, baseline, (id, *s))?,
            };
            let (jr, jj) = (j.dot(r0), j.norm_squared());
            if jj <= 0.0 || !jj.is_finite() {
                return None;
            }
            // The step, clipped to the dial's range, and the fall |r|² − |r + J·Δ|² it makes.
            let p = pot_param(id, *s);
            let wanted = (s - jr / jj).clamp(p.lo, p.hi);
            let d = wanted - s;
            let drop = -(2.0 * d * jr + d * d * jj);
            Some((Screened { pot: id.clone(), setting: *s, drop, wanted, alike: Vec::new() }, j))
        })
        .collect();
    columns.sort_by(|a, b| b.0.drop.total_cmp(&a.0.drop));
    let pool = POOL.min(KEPT / r0.len().max(1)).min(columns.len());
    for i in 0..pool {
        let mut alike: Vec<(String, f64)> = (0..pool)
            .filter(|&k| k != i)
            .map(|k| {
                let (a, b) = (&columns[i].1, &columns[k].1);
                (columns[k].0.pot.clone(), a.dot(b) / (a.norm() * b.norm()))
            })
            .filter(|(_, c)| c.abs() >= ALIKE)
            .collect();
        alike.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        columns[i].0.alike = alike;
    }
    let groups = groups(&columns[..pool], r0);
    let singles = columns.into_iter().map(|(s, _)| s).collect();
    Ok(Screen { singles, pairs: groups.0, triples: groups.1, differenced, left_out })
}

/// Every pot's column at its dial from the engine's sensitivities, all of them in one
/// simulation of each run; for a pot along which the engine takes no derivative, why.
fn exact(base: &Model, ctx: Context, baseline: &Fit, pots: &[(String, f64)]) -> Result<Columns, SimError> {
    let dials: Vec<(&str, f64)> = pots.iter().map(|(id, s)| (id.as_str(), *s)).collect();
    let model = match dials.is_empty() {
        true => None,
        false => base.extend(&[Arc::new(Hypothesis::pots(&dials))]),
    };
    let Some(model) = model else { return Ok(vec![Err("the pots could not be freed together".into()); pots.len()]) };
    let mut values: Vec<f64> = pots.iter().map(|(_, s)| *s).collect();
    values.extend(base.calibration_values(&baseline.values));
    let columns = model.columns(ctx, &values)?;
    let rows = baseline.r.len();
    let sized = |c: Result<DVector<f64>, String>| {
        c.and_then(|c| match c.len() == rows {
            true => Ok(c),
            false => Err(format!("its sensitivities gave {} residuals where the fit has {rows}", c.len())),
        })
    };
    Ok(columns.into_iter().take(pots.len()).map(sized).collect())
}

/// Pot `id`'s column at its dial `s` by a difference of 1 % of the dial (away from its end).
fn difference(base: &Model, ctx: Context, baseline: &Fit, (id, s): (&str, f64)) -> Option<DVector<f64>> {
    let model = base.extend(&[Arc::new(Hypothesis::pot(id, s))])?;
    let delta = if s < 0.99 { (0.01 * s).max(1e-4) } else { -(0.01 * s) };
    let mut values = vec![s + delta];
    values.extend(base.calibration_values(&baseline.values));
    let r1 = model.residuals(ctx, &values).ok()?;
    (r1.len() == baseline.r.len()).then(|| (r1 - &baseline.r) / delta)
}

/// The best pairs and triples of `pool` by the fall a joint Gauss–Newton step predicts; a set
/// whose step leaves a dial's range, or whose sensitivities cannot be told apart, is no
/// candidate.
fn groups(pool: &[(Screened, DVector<f64>)], r0: &DVector<f64>) -> (Vec<Group>, Vec<Group>) {
    let n = pool.len();
    let mut g = DMatrix::zeros(n, n);
    let b = DVector::from_iterator(n, pool.iter().map(|(_, j)| j.dot(r0)));
    for i in 0..n {
        for k in i..n {
            let v = pool[i].1.dot(&pool[k].1);
            g[(i, k)] = v;
            g[(k, i)] = v;
        }
    }
    // The unconstrained fall of a set: b_Sᵀ·G_S⁻¹·b_S, and the step −G_S⁻¹·b_S.
    let solve = |set: &[usize]| -> Option<(f64, DVector<f64>)> {
        let m = set.len();
        let gs = DMatrix::from_fn(m, m, |a, c| g[(set[a], set[c])]);
        // Nearly collinear sensitivities (two pots in series) make any split of the change fit.
        let det_scale: f64 = set.iter().map(|&i| g[(i, i)]).product();
        if gs.determinant() < 1e-6 * det_scale {
            return None;
        }
        let bs = DVector::from_fn(m, |a, _| b[set[a]]);
        let step = gs.cholesky()?.solve(&bs);
        Some((bs.dot(&step), step))
    };
    let group = |set: &[usize]| -> Option<Group> {
        let (drop, step) = solve(set)?;
        let fewer = (0..set.len())
            .map(|leave| {
                let sub: Vec<usize> = set.iter().enumerate().filter(|(a, _)| *a != leave).map(|(_, &i)| i).collect();
                solve(&sub).map_or(f64::INFINITY, |(d, _)| d)
            })
            .fold(0.0, f64::max);
        let m = set.len();
        let mut wanted = Vec::with_capacity(m);
        for (a, &i) in set.iter().enumerate() {
            let s = &pool[i].0;
            let w = s.setting - step[a];
            let p = pot_param(&s.pot, s.setting);
            if !(p.lo..=p.hi).contains(&w) {
                return None;
            }
            wanted.push(w);
        }
        let pots = set.iter().map(|&i| (pool[i].0.pot.clone(), pool[i].0.setting)).collect();
        Some(Group { pots, wanted, drop, fewer })
    };
    let best = |mut all: Vec<Group>| {
        all.sort_by(|a, b| b.drop.total_cmp(&a.drop));
        all.truncate(KEEP);
        all
    };
    let pairs: Vec<Group> = (0..n).flat_map(|i| (i + 1..n).map(move |k| [i, k])).filter_map(|s| group(&s)).collect();
    let triples: Vec<Group> = (0..n)
        .into_par_iter()
        .flat_map_iter(|i| (i + 1..n).flat_map(move |k| (k + 1..n).map(move |l| [i, k, l])))
        .filter_map(|s| group(&s))
        .collect();
    (best(pairs), best(triples))
}

/// The change of the information criterion a fall of `drop` in the misfit would make with
/// `k` more parameters, against `baseline` (negative is better).
pub fn delta_bic(baseline: &Fit, drop: f64, k: usize) -> f64 {
    let n = baseline.n.max(1) as f64;
    let after = (baseline.sse - drop).max(1e-300);
    n * (after / baseline.sse.max(1e-300)).ln() + k as f64 * n.ln()
}

/// How far a dial may stand from its expression's value: `patchboard pots`'s own tolerance
/// (half a unit of the third decimal, as a dial is read).
pub const POT_CHECK: f64 = 5e-4;

/// The dials of `patch` that disagree with their own expression (as `patchboard pots` flags
/// them: by more than [`POT_CHECK`]) and could explain the misfit alone, by the screen: (pot, dial, expression), the strongest first. With the dials as set,
/// such a pot is the first suspect among those that act alike — the thesis found pot 10 by
/// holding each dial against its expression.
pub fn disagreeing(
    patch: &patchboard_patch::Patch,
    screen: &Screen,
    baseline: &Fit,
    threshold: f64,
) -> Vec<(String, f64, f64)> {
    screen
        .singles
        .iter()
        .filter(|s| delta_bic(baseline, s.drop, 1) < -threshold)
        .filter_map(|s| {
            let e = expression_value(patch, &s.pot)?;
            ((s.setting - e).abs() > POT_CHECK).then(|| (s.pot.clone(), s.setting, e))
        })
        .collect()
}

/// A pot's expression evaluated in the patch, for "its expression gives …".
pub fn expression_value(patch: &patchboard_patch::Patch, pot: &str) -> Option<f64> {
    let e = patch.component(pot)?.field("expression")?;
    let src = e.as_str().map(str::to_string).or_else(|| e.as_f64().map(|v| v.to_string()))?;
    patchboard_patch::expr::Expr::parse(&src).ok()?.eval(&|n| patch.lookup(n)).ok()
}
