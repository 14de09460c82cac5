//! Classical RK4 on a fixed grid, with every mode change located.
//!
//! Steps go from grid point to grid point (multiples of `dt`), shortened to land on command
//! breakpoints, sample-hold instants and the end. Every mode is held through a step. When the
//! state at a step's end calls for other modes, the first instant that it does is found by
//! bisection on the step's cubic Hermite interpolant; the step is taken again, by RK4, to that
//! instant, where the modes change; the next step goes on to the grid. So a switch costs a
//! few evaluations and keeps the method's order, instead of a first-order error of up to a
//! step at every switch.

use crate::config::RunError;
use crate::program::{Modes, Plain, Program};
use crate::sim::{Landings, RunInProgress};
use crate::solver::{hermite, Work};
use crate::tangent::Tangents;

/// Mode changes located within one grid step before the rest of it is taken as the machine
/// would at its step rate (a chattering patch).
const MAX_EVENTS_PER_STEP: usize = 64;

/// One RK4 step from (t, x0) over `h` to `t1`, put back within its stops, and its end
/// (`Program::step_end`): (the modes differ, every amplifier within when known). `staged`:
/// with its stages left in `w.k` (for the tangents), else natively whole when there is
/// native code.
#[inline]
#[allow(clippy::too_many_arguments)]
fn step(
    p: &Program,
    staged: bool,
    (t, h, t1): (f64, f64, f64),
    x0: &[f64],
    (x1, f1): (&mut [f64], &mut [f64]),
    w: &mut Work,
    modes: &Modes,
    held: &[f64],
    live: &mut Modes,
) -> (bool, Option<bool>) {
    if staged {
        crate::solver::rk4_step(p, (t, h, w.keep), x0, x1, w, modes, held);
        p.clamp(x1);
        p.end(t1, t, x1, &mut w.v, f1, modes, held, live)
    } else {
        let times = [p.problem_time(t1), p.piece_time(t)];
        let (differs, within, _) = p.step_end(t, h, t1, times, x0, (x1, f1), w, modes, held, live);
        (differs, within)
    }
}

/// Returns the time reached (machine time) and whether the run halted. With `tangents`, they
/// are stepped through each step and jump at each located mode change.
pub(crate) fn run(sim: &mut RunInProgress, mut tangents: Option<&mut Tangents>) -> Result<(f64, bool), RunError> {
    let staged = tangents.is_some();
    sim.w.keep = tangents.as_ref().is_some_and(|t| t.is_chained());
    let p = sim.p;
    let beta = sim.beta();
    let (h0, t_end) = (sim.cfg.dt * beta, sim.t_end());
    let tol = 1e-12 * t_end.max(1.0);
    let mut landings = Landings::new(p, sim.cfg);
    let mut landing = landings.next(0.0);
    let mut grid: u64 = 1;
    let n = p.state_count();
    let (mut x0, mut x1, mut f1) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let mut scratch =
        Scratch { xe: vec![0.0; n], dxe: vec![0.0; n], ve: vec![0.0; p.signal_count()], live: p.blank_modes() };
    let mut live = p.blank_modes();
    let mut t = 0.0;
    let mut events_this_step = 0usize;
    let has_modes = p.mode_count() > 0;
    let mut check_modes = has_modes;
    // Whether a step may be one of the plain ones, taken by `plain_steps`.
    let plain = !staged && !sim.has_delays() && !p.has_instant_work();
    while t < t_end - tol {
        if plain && (check_modes || !has_modes) {
            let clock = Clock { h0, tol, landing };
            if plain_steps(sim, &clock, check_modes, &mut t, &mut grid, (&mut x1, &mut f1), &mut live)? {
                return Ok((t, true));
            }
        }
        while grid as f64 * h0 <= t + tol {
            grid += 1;
            events_this_step = 0;
            check_modes = has_modes;
        }
        let to_grid = grid as f64 * h0;
        let lands = landing <= to_grid + tol;
        let t1 = if lands { landing } else { to_grid };
        let h = t1 - t;
        // The step's start: x0 and, in w.k[0] until the step is done, its rates f0.
        x0.copy_from_slice(&sim.x);
        sim.prepare(t, h);
        let (differs, mut within) =
            step(p, staged, (t, h, t1), &x0, (&mut x1, &mut f1), &mut sim.w, &sim.modes, &sim.held, &mut live);
        let changes = check_modes && differs;
        let (t_new, event) = if changes {
            let at = Span { t, h, t1, tol, staged };
            let te = locate(sim, &at, &x0, (&mut x1, &mut f1), &mut scratch, &mut within);
            events_this_step += 1;
            if events_this_step > MAX_EVENTS_PER_STEP {
                // Chattering: finish this grid step as a fixed-step machine would.
                check_modes = false;
                sim.chatter += 1;
                sim.chatter_at.get_or_insert(t);
            }
            (te, true)
        } else {
            (t1, false)
        };
        sim.count_step(t_new, t_new - t)?;
        let hh = t_new - t;
        if let Some(tan) = tangents.as_deref_mut() {
            tan.step(p, t, t_new, &x0, (&sim.w.k, &sim.w.vk), &x1, &f1, &sim.w.v, &sim.modes, &sim.held, event);
        }
        let f0 = &sim.w.k[0];
        sim.tape.segment(p, &sim.modes, &sim.held, beta, t, t_new, &|theta, out| {
            hermite(hh, theta, &x0, f0, &x1, &f1, out)
        });
        std::mem::swap(&mut sim.x, &mut x1);
        // A change located at the very end of a step that lands lands all the same.
        let on_landing = lands && t_new >= t1;
        // The end's rates are the next step's first stage unless a command jumps here.
        std::mem::swap(&mut sim.w.k[0], &mut f1);
        let t_step = t;
        t = t_new;
        // With no modes at all there is nothing to settle: the instant is the common one.
        let settled = !event && (check_modes || !has_modes);
        sim.within = within;
        let before = (staged && event).then(|| sim.modes.clone());
        let halt = sim.instant(t, on_landing, !on_landing, settled);
        if let Some(tan) = tangents.as_deref_mut() {
            // The signals now were evaluated again on the pieces here after a change, else they
            // are the step end's.
            let piece = if event || on_landing { t } else { t_step };
            let plain = settled && !on_landing;
            tan.instant(p, t, piece, before.as_ref(), plain, &sim.x, &sim.w.v, &sim.w.k[0], &sim.modes, &sim.held);
        }
        if halt || sim.diverged().is_some() {
            return Ok((t, true));
        }
        if on_landing {
            landing = landings.next(t);
        }
    }
    Ok((t, false))
}

/// The grid's step `h0`, the location's tolerance `tol` and the next landing (machine time).
struct Clock {
    h0: f64,
    tol: f64,
    landing: f64,
}

/// The plain steps from machine time `t`, taken one after another: each from grid point to
/// grid point, landing on nothing, with no sample inside it and calling for no other mode
/// (when `check_modes`), so that its instant is the common one (lamps and recorder). They are
/// the steps of the general loop, to the bit, without its bookkeeping. Natively, every plain
/// step up to the next instant with work (a sample due, the budget's end) is one call into it,
/// which calls the step's own code for each (`Program::plain_run`). Stops at the first step that is not
/// plain, leaving it untaken (the general loop takes it); true when the run halted.
fn plain_steps(
    sim: &mut RunInProgress,
    c: &Clock,
    check_modes: bool,
    t: &mut f64,
    grid: &mut u64,
    (x1, f1): (&mut Vec<f64>, &mut Vec<f64>),
    live: &mut Modes,
) -> Result<bool, RunError> {
    let p = sim.p;
    // The problem time of the step's start: the one before's end.
    let mut tp = p.problem_time(*t);
    loop {
        let mut g = *grid;
        while g as f64 * c.h0 <= *t + c.tol {
            g += 1;
        }
        // Until native code takes them together, one step at a time: only the first need be plain.
        let most = if p.ready_native().is_some() { PLAIN_RUN } else { 1 };
        let n = plain_ahead(sim, c, (*t, g), most);
        if n == 0 {
            return Ok(false);
        }
        let t1 = g as f64 * c.h0;
        let h = t1 - *t;
        let times = [p.problem_time(t1), p.piece_of(tp)];
        let run = Plain { grid: g, h0: c.h0, n, modes: check_modes };
        let first = [*t, h, times[0], times[1]];
        let (differs, within, sane) =
            match p.plain_run(first, run, &mut sim.x, (x1, f1), &mut sim.w, &sim.modes, &sim.held, live) {
                // Natively, the plain steps up to the one that is not, or the n-th, in one call.
                Some(ran) => {
                    if ran.taken > 0 {
                        sim.count_steps(ran.taken as usize, ran.h);
                        g += ran.taken;
                        (*t, *grid) = ((g - 1) as f64 * c.h0, g - 1);
                    }
                    let (differs, within, sane) = ran.next;
                    (differs, Some(within), Some(sane))
                }
                None => p.step_end(*t, h, t1, times, &sim.x, (x1, f1), &mut sim.w, &sim.modes, &sim.held, live),
            };
        if check_modes && differs {
            return Ok(false);
        }
        // The step the native run left untaken (interpreted, the one step): taken here.
        let t1 = g as f64 * c.h0;
        let (h, tp1) = (t1 - *t, p.problem_time(t1));
        sim.count_step(t1, h)?;
        std::mem::swap(&mut sim.x, x1);
        std::mem::swap(&mut sim.w.k[0], f1);
        (*t, *grid, tp) = (t1, g, tp1);
        // The instant's work, the lamps and the recorder, when there is any.
        let quiet = sim.quiet(tp1, within);
        if !quiet {
            sim.within = within;
        }
        if (!quiet && sim.finish_instant(tp1)) || (sane != Some(true) && sim.diverged().is_some()) {
            return Ok(true);
        }
    }
}

/// How many plain steps may follow one another from machine time `t`, the first to grid
/// point `g`: each ends on the next grid point, none lands on anything or holds a sample inside
/// it, and none but the last has work at its end (a sample due); at most `most`, and no more
/// than the budget of steps leaves.
fn plain_ahead(sim: &RunInProgress, c: &Clock, (t, g): (f64, u64), most: usize) -> u64 {
    let (p, beta) = (sim.p, sim.beta());
    let cap = (sim.cfg.max_steps + 1).saturating_sub(sim.steps).min(most) as u64;
    let (mut n, mut from) = (0, t);
    while n < cap {
        let t1 = (g + n) as f64 * c.h0;
        let next_grid = t1 > from + c.tol;
        if !next_grid || c.landing <= t1 + c.tol || sim.tape.due_before(beta, t1).is_some() {
            break;
        }
        n += 1;
        if !sim.quiet(p.problem_time(t1), Some(true)) {
            break;
        }
        from = t1;
    }
    n
}

/// The most plain steps one call of native code takes.
const PLAIN_RUN: usize = 1 << 16;

/// A step being taken: from machine time `t`, of `h`, to `t1`; `tol` the location's
/// tolerance (machine time); `staged`: its stages kept for the tangents.
#[derive(Clone, Copy)]
struct Span {
    t: f64,
    h: f64,
    t1: f64,
    tol: f64,
    staged: bool,
}

/// The bisection's own state, signals and modes (`w.v` keeps those of the step's end for the
/// instant).
struct Scratch {
    xe: Vec<f64>,
    dxe: Vec<f64>,
    ve: Vec<f64>,
    live: Modes,
}

/// The first θ in (lo, hi] of a step of `h` at which `calls(θ)` holds, to `tol` (machine time):
/// `hi` when it holds nowhere before.
fn bisect(mut lo: f64, mut hi: f64, h: f64, tol: f64, mut calls: impl FnMut(f64) -> bool) -> f64 {
    while (hi - lo) * h > tol {
        let mid = 0.5 * (lo + hi);
        if calls(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// The instant within the step at which its state first calls for other modes, the step taken
/// again by RK4 to it (`x1`, `f1`, `sim.w` and `within` then are the instant's). Found on the
/// step's cubic Hermite interpolant; where RK4's own solution there does not call for the
/// change (a cubic's lobe below a state resting at nought), sought again on RK4's solution
/// itself, from there to the step's end, where it does.
fn locate(
    sim: &mut RunInProgress,
    at: &Span,
    x0: &[f64],
    (x1, f1): (&mut Vec<f64>, &mut Vec<f64>),
    s: &mut Scratch,
    within: &mut Option<bool>,
) -> f64 {
    let (p, Span { t, h, t1, tol, staged }) = (sim.p, *at);
    let Scratch { xe, dxe, ve, live } = s;
    let hi = bisect(0.0, 1.0, h, tol, |theta| {
        hermite(h, theta, x0, &sim.w.k[0], x1, f1, xe);
        p.eval(t + theta * h, t, xe, ve, dxe, &sim.modes, &sim.held);
        p.live(xe, ve, &sim.modes, live)
    });
    if hi >= 1.0 {
        return t1;
    }
    // Taken again by RK4 to the instant found: the stages are those of the shorter step.
    let mut retake = |te: f64, sim: &mut RunInProgress, x1: &mut Vec<f64>, f1: &mut Vec<f64>| {
        step(p, staged, (t, te - t, te), x0, (x1, f1), &mut sim.w, &sim.modes, &sim.held, live)
    };
    let (confirmed, w) = retake(t + hi * h, sim, x1, f1);
    *within = w;
    if confirmed {
        return t + hi * h;
    }
    let hi = bisect(hi, 1.0, h, tol, |theta| retake(t + theta * h, sim, x1, f1).0);
    let te = if hi >= 1.0 { t1 } else { t + hi * h };
    *within = retake(te, sim, x1, f1).1;
    te
}
