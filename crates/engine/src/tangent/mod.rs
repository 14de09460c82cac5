//! Forward sensitivities: how every recorded pen of a run moves with a run input, a parameter
//! or a pot dial, stepped alongside the run.
//!
//! For each direction (a name, and its step δ) the machine is set once more, at p + δ, and that
//! program F_δ is evaluated beside the run's own F. The tangent s = ∂x/∂p is stepped by the
//! derivative of the run's own RK4 step (internal differentiation): each stage's tangent is
//! the quotient
//!
//! ```text
//! k′ᵢ = [F_δ(tᵢ, xᵢ + δ·sᵢ) − F(tᵢ, xᵢ)] / δ,    sᵢ = s + cᵢ·h·k′ᵢ₋₁,
//! s₁ = s + h/6·(k′₁ + 2k′₂ + 2k′₃ + k′₄)
//! ```
//!
//! with every mode held as the run holds it: the difference quotient CVODES takes for a
//! sensitivity right-hand side (Hindmarsh et al., ACM TOMS 31, 2005, §3.2), here along the
//! tangent itself, so that the state moves by what p + δ would move it. That costs about one
//! evaluation a direction and stage; with many directions the same k′ᵢ = J(xᵢ)·sᵢ + ∂F/∂p is
//! instead chained through the blocks' partials once for all of them at the run's own stage
//! (`linear.rs`), and each direction costs a product ([`Way`]). The modes are the
//! run's, so the tangent never straddles a switch; between located changes it is the
//! derivative of the discrete solution the run records, to the quotient's ~1e-8 (on a step
//! that ends on a change, its last stage and end are differenced a thousandth of the step
//! before it, and after it the rates a sliver past it: `Last`, `Dir::lead`). At a located
//! mode change the instant τ of the switch moves with p; with g the guard's event function
//! ([`Guard::margin`]) the tangent jumps by the saltation of hybrid systems (Hiskens & Pai,
//! IEEE TCAS-I 47, 2000):
//!
//! ```text
//! dτ = −(∇g·s⁻ + ∂g/∂p) / ġ,    s⁺ = s⁻ + (f⁻ − f⁺)·dτ
//! ```
//!
//! A pen's sensitivity at a recorded instant is the same quotient of its signal, read from the
//! step's interpolants of the state and of the tangent.
//!
//! [`Guard::margin`]: crate::components::Guard::margin

use crate::config::RunConfig;
use crate::linear::Linear;
use crate::machine::Machine;
use crate::program::{Modes, Program};
use crate::recorder::Recording;
use crate::solver::hermite;
use crate::tape::Tape;
use stages::{Lanes, Step};
pub use stages::{Way, CHAINED_FROM};

mod jump;
mod stages;

/// The tangent along one direction.
struct Dir {
    /// The program at p + δ.
    p: Program,
    delta: f64,
    /// The tangent at the present instant and its rate there (the next step's first stage).
    s: Vec<f64>,
    ds: Vec<f64>,
    /// At the end of the step just taken, before its instant.
    s1: Vec<f64>,
    ds1: Vec<f64>,
    dk: [Vec<f64>; 3],
    xt: Vec<f64>,
    vt: Vec<f64>,
    kt: Vec<f64>,
    /// The tangents of its signals at a sample; at the end of the step just taken, its
    /// program's signals there (by differences) or its pens' tangents (chained, when a sample
    /// is due there).
    dv: Vec<f64>,
    ve: Vec<f64>,
    tape: Tape,
    /// How far past the located change just met (machine time) the tangent's rate is to be
    /// taken; nought between changes.
    lead: f64,
    /// Why the derivative could not be taken, once it could not.
    failed: Option<String>,
}

/// Which mode change an event was: a switch, or an integrator's stop (by state).
#[derive(Clone, Copy)]
enum Trigger {
    Switch(usize),
    Stop(usize),
}

/// Every direction's tangent through one run.
pub(crate) struct Tangents {
    dirs: Vec<Dir>,
    /// The run's signals and rates at the end of the step just taken, under the modes held
    /// through it, and the time the step began (its command pieces).
    v_end: Vec<f64>,
    f_end: Vec<f64>,
    piece: f64,
    /// The grid step (machine time), the most an instant may move with a direction.
    h0: f64,
    /// How far past a located change its event function is read (machine time): a sliver of
    /// the grid step, and far beyond the location's tolerance (the event function's value at
    /// the instant), so that a crossing reads as one and a jump a command made does not.
    eta0: f64,
    sx: Vec<f64>,
    sv: Vec<f64>,
    sdx: Vec<f64>,
    x4: Vec<f64>,
    f4: Vec<f64>,
    /// The derivative chained through the blocks, every direction's, where the stages are
    /// chained; else each direction's program is evaluated at every stage (`Way`).
    chain: Option<Linear>,
    /// The directions' tangents side by side through a chained step.
    lanes: Lanes,
    /// Each switch's component id, for what is said.
    switch_ids: Vec<String>,
}

/// The relative step of the difference quotients: √ε.
const REL: f64 = 1.4901161193847656e-8;

impl Tangents {
    /// The tangents of `wrt` (each a name `Machine::set` takes and its value now) for a run of
    /// `m` by `cfg`: a direction that cannot be set at p ± δ is an error; one whose p + δ moves
    /// a command's breakpoint or the time scale has no derivative here (it is said why).
    pub fn new(m: &Machine, cfg: &RunConfig, wrt: &[(String, f64)], way: Way) -> Result<Tangents, (String, String)> {
        let p = &m.program;
        let pens: Vec<_> = m.plan.pens.iter().map(|(pen, s)| (pen.clone(), *s)).collect();
        let (n, sig) = (p.state_count(), p.signal_count());
        let mut dirs = Vec::with_capacity(wrt.len());
        for (name, value) in wrt {
            let (q, delta) = stepped(m, name, *value)?;
            let failed = if q.time_scale.to_bits() != p.time_scale.to_bits() {
                Some("it changes the time scale".to_string())
            } else if q.breaks != p.breaks {
                Some("it moves the instant of a command's step or ramp (a breakpoint)".to_string())
            } else {
                None
            };
            let s = q.initial_state().iter().zip(p.initial_state()).map(|(a, b)| (a - b) / delta).collect();
            dirs.push(Dir {
                p: q,
                delta,
                s,
                ds: vec![0.0; n],
                s1: vec![0.0; n],
                ds1: vec![0.0; n],
                dk: std::array::from_fn(|_| vec![0.0; n]),
                xt: vec![0.0; n],
                vt: vec![0.0; sig],
                kt: vec![0.0; n],
                dv: vec![0.0; sig],
                ve: vec![0.0; sig],
                tape: Tape::new(p, cfg, pens.clone()),
                lead: 0.0,
                failed,
            });
        }
        let chained = match way {
            Way::Chained => true,
            Way::Differenced => false,
            Way::Cheaper => dirs.len() >= CHAINED_FROM[usize::from(!p.is_native())],
        };
        let chain = chained.then(|| {
            let programs: Vec<_> = dirs.iter().map(|d| (&d.p, d.delta)).collect();
            let (lin, unshaped) = Linear::new(p, &programs, pens.iter().map(|(_, s)| *s).collect());
            for (d, why) in dirs.iter_mut().zip(unshaped) {
                d.failed = d.failed.take().or(why);
            }
            lin
        });
        let lanes = if chain.is_some() { Lanes::new(n, dirs.len()) } else { Lanes::default() };
        Ok(Tangents {
            dirs,
            v_end: vec![0.0; sig],
            f_end: vec![0.0; n],
            piece: 0.0,
            h0: cfg.dt * p.time_scale,
            eta0: (1e-6 * cfg.dt).max(1e-8 * cfg.t_end.max(1.0)) * p.time_scale,
            sx: vec![0.0; n],
            sv: vec![0.0; sig],
            sdx: vec![0.0; n],
            x4: vec![0.0; n],
            f4: vec![0.0; n],
            lanes,
            chain,
            switch_ids: p.guards.iter().map(|(s, _)| m.id(*s).to_string()).collect(),
        })
    }

    /// Whether each stage's derivative is chained through the blocks (the run then keeps its
    /// inner stages' signals, `Work::keep`), rather than differenced.
    pub fn is_chained(&self) -> bool {
        self.chain.is_some()
    }

    /// After the run's step of `h` from (t, x0), its stages `k` (`k[0..4]`, RK4's; `vk` the
    /// signals of the inner three, where the run keeps them: [`Tangents::is_chained`]), to `x1`
    /// with rates `f1` and signals `v1` there, every mode held as `modes`: each tangent
    /// stepped, and the samples strictly inside the step recorded. `event`: the step ends on
    /// a located mode change, whose event function may be a kink of the rates (a dead band
    /// left): the tangent's rate at the end, which the samples inside read, is then taken a
    /// sliver before it, on the side the step comes from.
    #[allow(clippy::too_many_arguments)]
    pub fn step(
        &mut self,
        p: &Program,
        t: f64,
        t1: f64,
        x0: &[f64],
        (k, vk): (&[Vec<f64>], &[Vec<f64>]),
        x1: &[f64],
        f1: &[f64],
        v1: &[f64],
        modes: &Modes,
        held: &[f64],
        event: bool,
    ) {
        let h = t1 - t;
        self.v_end.copy_from_slice(v1);
        self.f_end.copy_from_slice(f1);
        self.piece = t;
        // The last stage and the end, on the located change when the step ends on one: taken
        // a sliver back from it.
        let back = if event { 1e-3 * h } else { 0.0 };
        let st = Step { t, h, t1, back, x0, k, vk, x1, f1, v1, modes, held, event };
        match self.chain.is_some() {
            true => self.chained(p, &st),
            false => self.differenced(p, &st),
        }
        self.inside(p, (t, t1), (x0, &k[0]), (x1, f1), modes, held);
        for d in self.dirs.iter_mut().filter(|d| d.failed.is_none()) {
            std::mem::swap(&mut d.s, &mut d.s1);
            std::mem::swap(&mut d.ds, &mut d.ds1);
        }
    }

    /// The samples strictly inside the step from `t` to `t1` (machine time; the state and rate
    /// at either end `x0`, `f0` and `x1`, `f1`): the run's state and signals from its
    /// interpolant, once for every direction, each direction's from its tangent's.
    fn inside(
        &mut self,
        p: &Program,
        (t, t1): (f64, f64),
        (x0, f0): (&[f64], &[f64]),
        (x1, f1): (&[f64], &[f64]),
        modes: &Modes,
        held: &[f64],
    ) {
        let (beta, h) = (p.time_scale, t1 - t);
        // Every direction's tape keeps the run's schedule: the first says what is due.
        while let Some(ts) = self.dirs.first().and_then(|d| d.tape.due_before(beta, t1)) {
            let theta = ((ts * beta - t) / h).clamp(0.0, 1.0);
            hermite(h, theta, x0, f0, x1, f1, &mut self.sx);
            p.eval(ts * beta, t, &self.sx, &mut self.sv, &mut self.sdx, modes, held);
            if let Some(lin) = self.chain.as_mut() {
                lin.at(p, (p.problem_time(ts * beta), p.piece_time(t)), &self.sv, modes, held, true);
            }
            for (l, d) in self.dirs.iter_mut().enumerate() {
                hermite(h, theta, &d.s, &d.ds, &d.s1, &d.ds1, &mut d.xt);
                match &self.chain {
                    Some(lin) => lin.pens(l, &d.xt, &mut d.dv),
                    None if d.failed.is_none() => {
                        for (x, s) in d.xt.iter_mut().zip(&self.sx) {
                            *x = s + d.delta * *x;
                        }
                        d.p.eval(ts * beta, t, &d.xt, &mut d.vt, &mut d.kt, modes, held);
                        quotient(&mut d.dv, &d.vt, &self.sv, d.delta);
                    }
                    None => {}
                }
                d.tape.push(ts, &d.dv);
            }
        }
    }

    /// At the instant the run has reached, machine time `t`: state `x`, signals `v` and rates
    /// `k0` under `modes` (evaluated on the pieces of `piece`). `before`: the modes held through
    /// the step, when it ended on a located mode change, across which each tangent jumps;
    /// `plain`: the step ended on neither a change nor a landing, its modes checked. Then every
    /// tangent's rate and the pens' sensitivities due now.
    #[allow(clippy::too_many_arguments)]
    pub fn instant(
        &mut self,
        p: &Program,
        t: f64,
        piece: f64,
        before: Option<&Modes>,
        plain: bool,
        x: &[f64],
        v: &[f64],
        k0: &[f64],
        modes: &Modes,
        held: &[f64],
    ) {
        // A step landed on a located change whose state there does not yet call for it jumps
        // nothing: the next, short step meets it.
        if let Some(before) = before.filter(|b| *b != modes) {
            self.jump(p, t, before, x, k0, modes, held);
        }
        // The common instant (`plain`: no change, no landing, the modes checked), on the pieces
        // of the step's end: its evaluation there is the tangent's rate and signals now.
        let (tp, chained) = (t / p.time_scale, self.chain.is_some());
        for d in &mut self.dirs {
            if plain && d.failed.is_none() {
                match chained {
                    true => std::mem::swap(&mut d.dv, &mut d.ve),
                    false => quotient(&mut d.dv, &d.ve, v, d.delta),
                }
            } else if d.failed.is_none() {
                // Past a change, the rates are taken a lead beyond it, on the side the run goes
                // on to, whatever side of a kink there the direction's own state lies.
                let (xb, vb, kb) = if d.lead > 0.0 {
                    for (b, (x, f)) in self.sx.iter_mut().zip(x.iter().zip(k0)) {
                        *b = x + d.lead * f;
                    }
                    p.eval(t + d.lead, piece, &self.sx, &mut self.sv, &mut self.sdx, modes, held);
                    (&self.sx[..], &self.sv[..], &self.sdx[..])
                } else {
                    (x, v, k0)
                };
                for ((xt, x), s) in d.xt.iter_mut().zip(xb).zip(&d.s) {
                    *xt = x + d.delta * s;
                }
                d.p.eval(t + d.lead, piece, &d.xt, &mut d.vt, &mut d.kt, modes, held);
                quotient(&mut d.ds, &d.kt, kb, d.delta);
                quotient(&mut d.dv, &d.vt, vb, d.delta);
                d.lead = 0.0;
            }
            d.tape.at(tp, &d.dv);
        }
    }

    /// Each direction's recording (d pen / d p at every sample) or why it has none.
    pub fn finish(self) -> Vec<Result<Recording, String>> {
        self.dirs.into_iter().map(|d| d.failed.map_or_else(|| Ok(d.tape.finish()), Err)).collect()
    }
}

/// `out = (a − b) / δ`, element by element.
#[inline]
fn quotient(out: &mut [f64], a: &[f64], b: &[f64], delta: f64) {
    for ((o, a), b) in out.iter_mut().zip(a).zip(b) {
        *o = (a - b) / delta;
    }
}

/// The program at `name` = `value` + δ (or − δ where + δ is refused), and δ.
fn stepped(m: &Machine, name: &str, value: f64) -> Result<(Program, f64), (String, String)> {
    let delta = REL * value.abs().max(1.0);
    let mut why = String::new();
    for d in [delta, -delta] {
        let mut q = m.clone();
        match q.set(name, patchboard_patch::InputValue::Number(value + d)) {
            Ok(()) => return Ok((q.program, d)),
            Err(e) => why = e.to_string(),
        }
    }
    Err((name.to_string(), why))
}
