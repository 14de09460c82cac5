//! The tangent's jump at a located mode change: the saltation of hybrid systems, from the
//! guard's event function read just past the instant (the module doc of `tangent` gives it).

use super::{Dir, Tangents, Trigger};
use crate::program::{Modes, Program};

impl Tangents {
    /// The saltation at a located mode change at machine time `t` (from the modes `before` to
    /// `after`, whose rates at `x` are `f_after`).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn jump(
        &mut self,
        p: &Program,
        t: f64,
        before: &Modes,
        x: &[f64],
        f_after: &[f64],
        after: &Modes,
        held: &[f64],
    ) {
        // The event functions just past the instant, the modes still held. Past it, not
        // before: an event function may be flat on the side it comes from (a dead band's
        // output, nought until the band is left).
        let eta0 = self.eta0;
        let ahead = Ahead { p, t, piece: self.piece, x, f: &self.f_end, before, after, held };
        ahead.at(eta0, &mut self.sx, &mut self.sv, &mut self.sdx);
        let Some((trigger, g0, g1)) = self.trigger(p, x, before, after) else {
            let why = format!("at t = {:.6} s {}", t / p.time_scale, self.unmeasured(before, after));
            for d in &mut self.dirs {
                d.failed.get_or_insert_with(|| why.clone());
            }
            return;
        };
        if g0.abs() >= (g1 - g0).abs() {
            // Not a crossing: a command's jump at a breakpoint turned it, and the breakpoint
            // does not move with any direction (one that moves it has no derivative): dτ = 0.
            self.dirs.iter_mut().for_each(|d| d.lead = eta0);
            return;
        }
        for d in self.dirs.iter_mut().filter(|d| d.failed.is_none()) {
            // Far enough past the instant that this direction's own crossing lies behind too.
            let (mut eta, mut dtau) = (eta0, None);
            for _ in 0..4 {
                dtau = ahead.dtau(d, trigger, g0, eta, (&mut self.sx, &mut self.sv, &mut self.sdx));
                match dtau {
                    Some(dt) if dt.is_finite() && 4.0 * (d.delta * dt).abs() > eta => eta = 16.0 * (d.delta * dt).abs(),
                    _ => break,
                }
            }
            let dtau = dtau.filter(|dt| dt.is_finite() && 4.0 * (d.delta * dt).abs() <= eta);
            let Some(dtau) = dtau.filter(|dt| (dt * d.delta).abs() <= self.h0) else {
                d.failed = Some(format!(
                    "at t = {:.6} s the switch grazes (its event function barely crosses zero): the instant does not move smoothly with it",
                    t / p.time_scale
                ));
                continue;
            };
            for ((s, fb), fa) in d.s.iter_mut().zip(&self.f_end).zip(f_after) {
                *s += (fb - fa) * dtau;
            }
            // Well past where this direction's own change lies, and never nought.
            d.lead = (8.0 * (d.delta * dtau).abs()).max(eta0);
        }
    }

    /// The mode change that made the event, with its event function at the instant and just
    /// past it (`sv`): of those that changed and have one, the one that crosses zero soonest
    /// along the flow. One that turned because another did (a comparator on a rate held at
    /// nought while stuck) does not cross at all; one that a command's jump turned stands well
    /// past its zero already.
    fn trigger(&self, p: &Program, x: &[f64], before: &Modes, after: &Modes) -> Option<(Trigger, f64, f64)> {
        let switches =
            (0..before.switches.len()).filter(|&k| before.switches[k] != after.switches[k]).map(Trigger::Switch);
        let stops = (0..before.stops.len()).filter(|&k| before.stops[k] != after.stops[k]).map(Trigger::Stop);
        switches
            .chain(stops)
            .filter_map(|tr| {
                let g0 = margin(p, tr, x, &self.v_end, before, after)?;
                let g1 = margin(p, tr, &self.sx, &self.sv, before, after)?;
                let soon = if g1 != g0 { (g0 / (g1 - g0)).abs() } else { f64::INFINITY };
                Some((tr, g0, g1, soon))
            })
            .min_by(|a, b| a.3.total_cmp(&b.3))
            .map(|(tr, g0, g1, _)| (tr, g0, g1))
    }

    /// What changed at an event none of whose changes has an event function.
    fn unmeasured(&self, before: &Modes, after: &Modes) -> String {
        let ids: Vec<&str> = (0..before.switches.len())
            .filter(|&k| before.switches[k] != after.switches[k])
            .map(|k| self.switch_ids[k].as_str())
            .collect();
        format!("`{}` switched, and it has no event function whose crossing the instant follows", ids.join("`, `"))
    }
}

/// The run just past a located change at machine time `t` (state `x`, rates `f` under the
/// modes `before`, held a little beyond it), where its event function is read.
struct Ahead<'a> {
    p: &'a Program,
    t: f64,
    piece: f64,
    x: &'a [f64],
    f: &'a [f64],
    before: &'a Modes,
    after: &'a Modes,
    held: &'a [f64],
}

impl Ahead<'_> {
    /// The run's state `eta` past the instant into `x`, its signals into `v`.
    fn at(&self, eta: f64, x: &mut [f64], v: &mut [f64], dx: &mut [f64]) {
        for (b, (x0, f)) in x.iter_mut().zip(self.x.iter().zip(self.f)) {
            *b = x0 + eta * f;
        }
        self.p.eval(self.t + eta, self.piece, x, v, dx, self.before, self.held);
    }

    /// How direction `d` moves the instant: dτ = −(∂g along it)/ġ, both read `eta` past the
    /// instant (`g0`: the event function at it); `None` where the event function is not read.
    fn dtau(
        &self,
        d: &mut Dir,
        trigger: Trigger,
        g0: f64,
        eta: f64,
        scratch: (&mut [f64], &mut [f64], &mut [f64]),
    ) -> Option<f64> {
        let (x, v, dx) = scratch;
        self.at(eta, x, v, dx);
        let g1 = margin(self.p, trigger, x, v, self.before, self.after)?;
        for ((xt, x), s) in d.xt.iter_mut().zip(x.iter()).zip(&d.s) {
            *xt = x + d.delta * s;
        }
        d.p.eval(self.t + eta, self.piece, &d.xt, &mut d.vt, &mut d.kt, self.before, self.held);
        let dg = (margin(&d.p, trigger, &d.xt, &d.vt, self.before, self.after)? - g1) / d.delta;
        Some(-dg / ((g1 - g0) / eta))
    }
}

/// The event function of a mode change at state `x`, signals `v` (before the change): a
/// switch's guard's, an integrator's distance to the stop it reaches, or its push off the stop
/// it leaves.
fn margin(p: &Program, trigger: Trigger, x: &[f64], v: &[f64], before: &Modes, after: &Modes) -> Option<f64> {
    match trigger {
        Trigger::Switch(k) => p.guards[k].1.margin(v, before.switches[k]),
        Trigger::Stop(k) => {
            let integ = &p.states[k].1;
            let (lo, hi) = integ.limits?;
            Some(match (before.stops[k], after.stops[k]) {
                (0, s) if s > 0 => x[k] - hi,
                (0, _) => x[k] - lo,
                _ => integ.raw_rate(v),
            })
        }
    }
}
