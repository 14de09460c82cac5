//! How a tangent is stepped through one of the run's RK4 steps, each stage's derivative taken
//! one of two ways (`Way`): by each direction's program evaluated at the run's stage moved
//! along it, differenced with the run's (`Dir::step`); or chained through the blocks'
//! partials at the run's own stage once for every direction (`linear.rs`).

use super::{quotient, Dir, Tangents};
use crate::program::{Modes, Program};

/// How each stage's derivative is taken: by each direction's program evaluated there
/// (`Differenced`, about one evaluation a direction), or chained through the blocks'
/// partials once for every direction (`Chained`: on Figure 4 about five evaluations' worth a
/// point as native code, more interpreted, then a few products a direction); `Cheaper`:
/// whichever costs less for so many directions ([`CHAINED_FROM`]). The same derivative
/// either way, to the difference quotients' ~1e-8.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Way {
    Cheaper,
    Chained,
    Differenced,
}

/// From how many directions the chain costs less than the differences, measured on the
/// Figure 4 patch (`benches/sensitivities.rs`): where the program runs as native code (its
/// evaluations cheap), and where it is interpreted.
pub const CHAINED_FROM: [usize; 2] = [6, 3];

impl Tangents {
    /// Each direction's tangent through the run's step `st`, its stages' rates and its end's
    /// chained through the blocks at the run's own stages, every direction at once ([`Lanes`]).
    pub(super) fn chained(&mut self, p: &Program, st: &Step) {
        let Some(lin) = self.chain.as_mut() else { return };
        let Step { t, h, t1, back, x0, k, vk, .. } = *st;
        let (n, pp) = (x0.len(), p.piece_time(t));
        let w = &mut self.lanes;
        w.gather(&self.dirs);
        for (i, c) in [0.5, 0.5, 1.0].into_iter().enumerate() {
            // The run's own stage, and its signals there (the last moved back from a change).
            let at = if i == 2 { t + h - back } else { t + c * h };
            let v = if i == 2 && st.event {
                for j in 0..n {
                    self.sx[j] = (x0[j] + h * k[2][j]) - back * k[3][j];
                }
                p.eval(at, t, &self.sx, &mut self.sv, &mut self.sdx, st.modes, st.held);
                &self.sv
            } else {
                &vk[i]
            };
            lin.at(p, (p.problem_time(at), pp), v, st.modes, st.held, false);
            let prev = if i == 0 { &w.ds } else { &w.dk[i - 1] };
            for ((x, s), r) in w.xt.iter_mut().zip(&w.s).zip(prev) {
                *x = s + c * h * r;
            }
            lin.rates(&w.xt, &mut w.dk[i]);
        }
        let [dk2, dk3, dk4] = &w.dk;
        for (j, s1) in w.s1.iter_mut().enumerate() {
            *s1 = w.s[j] + h / 6.0 * (w.ds[j] + 2.0 * (dk2[j] + dk3[j]) + dk4[j]);
        }
        let ve = if st.event {
            for j in 0..n {
                self.sx[j] = st.x1[j] - back * st.f1[j];
            }
            p.eval(t1 - back, t, &self.sx, &mut self.sv, &mut self.sdx, st.modes, st.held);
            &self.sv
        } else {
            st.v1
        };
        // The pens at the end, where a sample may fall on it.
        let due = self.dirs.first().is_some_and(|d| d.tape.due_at(t1 / p.time_scale));
        lin.at(p, (p.problem_time(t1 - back), pp), ve, st.modes, st.held, due);
        lin.rates(&w.s1, &mut w.ds1);
        w.scatter(&mut self.dirs);
        if due {
            for (l, d) in self.dirs.iter_mut().enumerate() {
                lin.pens(l, &d.s1, &mut d.ve);
            }
        }
    }

    /// Each direction's tangent through the run's step `st`, its own program evaluated at the
    /// run's stages moved along it (`Dir::step`).
    pub(super) fn differenced(&mut self, p: &Program, st: &Step) {
        let Step { t, h, t1, back, x0, k, x1, f1, modes, held, .. } = *st;
        for j in 0..x0.len() {
            self.x4[j] = (x0[j] + h * k[2][j]) - back * k[3][j];
            self.sx[j] = x1[j] - back * f1[j];
        }
        if st.event {
            p.rates(t + h - back, t, &self.x4, &mut self.sv, &mut self.f4, modes, held);
            p.rates(t1 - back, t, &self.sx, &mut self.sv, &mut self.sdx, modes, held);
        } else {
            self.f4.copy_from_slice(&k[3]);
            self.sdx.copy_from_slice(f1);
        }
        let last = Last { back, t1, x4: &self.x4, f4: &self.f4, xe: &self.sx, fe: &self.sdx };
        for d in self.dirs.iter_mut().filter(|d| d.failed.is_none()) {
            d.step(t, h, x0, k, &last, modes, held);
        }
    }
}

impl Dir {
    /// The tangent through the run's step (its stages `k`), into `s1`, and its rate `ds1` (its
    /// program's signals `ve`) where `last` says: its program evaluated at each stage moved
    /// along it, differenced with the run's.
    #[allow(clippy::too_many_arguments)]
    fn step(&mut self, t: f64, h: f64, x0: &[f64], k: &[Vec<f64>], last: &Last, modes: &Modes, held: &[f64]) {
        let dl = self.delta;
        for (i, c) in [0.5, 0.5, 1.0].into_iter().enumerate() {
            for j in 0..x0.len() {
                let prev = if i == 0 { self.ds[j] } else { self.dk[i - 1][j] };
                // The run's own stage state, as its step forms it, then moved along the tangent.
                let base = if i == 2 { last.x4[j] } else { x0[j] + c * h * k[i][j] };
                self.xt[j] = base + dl * (self.s[j] + c * h * prev);
            }
            let (at, base) = if i == 2 { (t + h - last.back, last.f4) } else { (t + c * h, &k[i + 1][..]) };
            self.p.rates(at, t, &self.xt, &mut self.vt, &mut self.kt, modes, held);
            quotient(&mut self.dk[i], &self.kt, base, dl);
        }
        let [dk2, dk3, dk4] = &self.dk;
        for j in 0..x0.len() {
            self.s1[j] = self.s[j] + h / 6.0 * (self.ds[j] + 2.0 * (dk2[j] + dk3[j]) + dk4[j]);
            self.xt[j] = last.xe[j] + dl * self.s1[j];
        }
        self.p.eval(last.t1 - last.back, t, &self.xt, &mut self.ve, &mut self.kt, modes, held);
        quotient(&mut self.ds1, &self.kt, last.fe, dl);
    }
}

/// The run's step the tangents follow: from (t, x0) over `h` to `t1`, its stages `k` and the signals
/// of its inner ones `vk`, to `x1` with rates `f1` and signals `v1`, every mode held as
/// `modes`; `event`: it ends on a located change, its last stage and end then taken `back`
/// (machine time) before it.
pub(super) struct Step<'a> {
    pub(super) t: f64,
    pub(super) h: f64,
    pub(super) t1: f64,
    pub(super) back: f64,
    pub(super) x0: &'a [f64],
    pub(super) k: &'a [Vec<f64>],
    pub(super) vk: &'a [Vec<f64>],
    pub(super) x1: &'a [f64],
    pub(super) f1: &'a [f64],
    pub(super) v1: &'a [f64],
    pub(super) modes: &'a Modes,
    pub(super) held: &'a [f64],
    pub(super) event: bool,
}

/// Where a step's last stage and end are differenced: `back` (machine time) before the
/// located change the step ends on at `t1` (nought for any other step), the run's states and
/// rates there (the last stage's, the end's).
struct Last<'a> {
    back: f64,
    t1: f64,
    x4: &'a [f64],
    f4: &'a [f64],
    xe: &'a [f64],
    fe: &'a [f64],
}

/// Every direction's tangent through a chained step, laid out by state with the directions
/// side by side (`s[j·lanes + lane]`), so that each stage is one pass over them all: the
/// tangent and its rate at the step's start, each stage's rate, the stage's tangent, and the
/// tangent and its rate at the step's end.
#[derive(Default)]
pub(super) struct Lanes {
    s: Vec<f64>,
    ds: Vec<f64>,
    dk: [Vec<f64>; 3],
    xt: Vec<f64>,
    s1: Vec<f64>,
    ds1: Vec<f64>,
}

impl Lanes {
    /// Room for `lanes` directions of `n` states.
    pub(super) fn new(n: usize, lanes: usize) -> Lanes {
        let m = || vec![0.0; n * lanes];
        Lanes { s: m(), ds: m(), dk: std::array::from_fn(|_| m()), xt: m(), s1: m(), ds1: m() }
    }

    /// Each direction's tangent and rate at the step's start, from its own.
    fn gather(&mut self, dirs: &[Dir]) {
        let lanes = dirs.len();
        for (l, d) in dirs.iter().enumerate() {
            for (j, (s, ds)) in d.s.iter().zip(&d.ds).enumerate() {
                self.s[j * lanes + l] = *s;
                self.ds[j * lanes + l] = *ds;
            }
        }
    }

    /// Each direction's tangent and rate at the step's end, into its own.
    fn scatter(&self, dirs: &mut [Dir]) {
        let lanes = dirs.len();
        for (l, d) in dirs.iter_mut().enumerate() {
            for (j, (s1, ds1)) in d.s1.iter_mut().zip(&mut d.ds1).enumerate() {
                *s1 = self.s1[j * lanes + l];
                *ds1 = self.ds1[j * lanes + l];
            }
        }
    }
}
