//! The two steppers: classical RK4 (with a cubic Hermite interpolant between its step ends)
//! and Dormand–Prince 5(4) with its dense output. Both hold every mode through a step.
#![allow(clippy::needless_range_loop)] // index loops read closest to the tableaux

use crate::program::{Modes, Plain, Program, Ran, StepEnd};

/// Scratch space for one run, allocated once.
pub(crate) struct Work {
    pub v: Vec<f64>,
    /// The signals at RK4's three inner stages, each evaluated whole, where `keep` (for
    /// tangents chained through the blocks there).
    pub vk: [Vec<f64>; 3],
    pub keep: bool,
    pub k: [Vec<f64>; 7],
    pub xt: Vec<f64>,
    pub y1: Vec<f64>,
}

impl Work {
    pub fn new(p: &Program) -> Self {
        let n = p.state_count();
        Work {
            v: vec![0.0; p.signal_count()],
            vk: std::array::from_fn(|_| vec![0.0; p.signal_count()]),
            keep: false,
            k: std::array::from_fn(|_| vec![0.0; n]),
            xt: vec![0.0; n],
            y1: vec![0.0; n],
        }
    }
}

impl Program {
    /// A whole RK4 step from (t, x0) over `h` (machine time), `w.k[0]` the rates at its start,
    /// into `x1`, put back within its stops (`Program::clamp`), and its end at machine time
    /// `t1` as `Program::end` gives it (the signals into `w.v`, the rates into `f1`, the modes
    /// they call for into `out`); `[tp, pp]` are the end's problem time and the step's piece
    /// time (`problem_time(t1)`, `piece_time(t)`, which a run of plain steps knows from the
    /// step before without dividing again). Returns (the modes differ, every amplifier within,
    /// every state within ±`SANE`), the last two when native code can say. Natively one call,
    /// the end's evaluation on the values the step leaves in registers.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn step_end(
        &self,
        t: f64,
        h: f64,
        t1: f64,
        [tp, pp]: [f64; 2],
        x0: &[f64],
        (x1, f1): (&mut [f64], &mut [f64]),
        w: &mut Work,
        modes: &Modes,
        held: &[f64],
        out: &mut Modes,
    ) -> (bool, Option<bool>, Option<bool>) {
        match self.ready_step() {
            Some(n) => {
                self.check_sized(x0, (x1, f1), w, modes, held, out);
                let Work { v, k, .. } = w;
                let end = StepEnd { x1, f1, v, out };
                let (differs, within, sane) = n.step_end(self, t, h, tp, pp, x0, &k[0], end, modes, held);
                (differs, Some(within), Some(sane))
            }
            None => {
                rk4_step(self, (t, h, false), x0, x1, w, modes, held);
                self.clamp(x1);
                let (differs, within) = self.end(t1, t, x1, &mut w.v, f1, modes, held, out);
                (differs, within, None)
            }
        }
    }

    /// The plain steps of `run` natively, in one call (`NativeCode::plain_run`), from (t, x)
    /// with `w.k[0]` the rates there and the first step's times `first` (t, h, its end's
    /// problem time, its piece time); `x` and `w.k[0]` are left where the last taken ended, the
    /// step after them as `step_end` leaves it. None until all the native code is made.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn plain_run(
        &self,
        first: [f64; 4],
        run: Plain,
        x: &mut [f64],
        (x1, f1): (&mut [f64], &mut [f64]),
        w: &mut Work,
        modes: &Modes,
        held: &[f64],
        out: &mut Modes,
    ) -> Option<Ran> {
        // `pb_run` is made with the rest, after the step.
        let n = self.ready_native()?;
        self.check_sized(x, (x1, f1), w, modes, held, out);
        let Work { v, k, .. } = w;
        Some(n.plain_run(self, first, run, (x, &mut k[0]), StepEnd { x1, f1, v, out }, modes, held))
    }

    /// Panics unless every buffer of a native step is sized for the program: native code
    /// reads and writes them unchecked.
    fn check_sized(&self, x0: &[f64], (x1, f1): (&[f64], &[f64]), w: &Work, modes: &Modes, held: &[f64], out: &Modes) {
        let n_x = self.states.len();
        assert!(
            x0.len() == n_x
                && x1.len() == n_x
                && f1.len() == n_x
                && w.k[0].len() == n_x
                && w.v.len() == self.signals
                && modes.switches.len() == self.guards.len()
                && modes.stops.len() == n_x
                && out.switches.len() == self.guards.len()
                && out.stops.len() == n_x
                && held.len() == self.held_len,
            "buffers sized for another program"
        );
    }
}

/// One RK4 step of size `h` from (t, x0), with `w.k[0]` the rate at (t, x0) under `modes`.
/// Leaves the new state in `out` (the stages in `w.k[1..4]`; `keep`: their signals in
/// `w.vk`, each evaluated whole).
#[inline]
#[allow(clippy::too_many_arguments)]
pub(crate) fn rk4_step(
    p: &Program,
    (t, h, keep): (f64, f64, bool),
    x0: &[f64],
    out: &mut [f64],
    w: &mut Work,
    modes: &Modes,
    held: &[f64],
) {
    let Work { v, vk, k, xt, .. } = w;
    let [k1, k2, k3, k4, ..] = k;
    let stage = |xt: &mut [f64], k: &[f64], c: f64| {
        for ((s, x), k) in xt.iter_mut().zip(x0).zip(k) {
            *s = x + c * h * k;
        }
    };
    let mut rates = |at: f64, xt: &[f64], i: usize, k: &mut [f64]| match keep {
        true => p.eval(at, t, xt, &mut vk[i], k, modes, held),
        false => p.rates(at, t, xt, v, k, modes, held),
    };
    stage(xt, k1, 0.5);
    rates(t + 0.5 * h, xt, 0, k2);
    stage(xt, k2, 0.5);
    rates(t + 0.5 * h, xt, 1, k3);
    stage(xt, k3, 1.0);
    rates(t + h, xt, 2, k4);
    for ((((o, x), a), (b, c)), d) in out.iter_mut().zip(x0).zip(k1.iter()).zip(k2.iter().zip(k3.iter())).zip(k4.iter())
    {
        *o = x + h / 6.0 * (a + 2.0 * (b + c) + d);
    }
}

/// The cubic Hermite interpolant at fraction θ of a step of size `h` from (x0, f0) to
/// (x1, f1): third-order between RK4's step ends, exact at both.
#[inline]
pub(crate) fn hermite(h: f64, theta: f64, x0: &[f64], f0: &[f64], x1: &[f64], f1: &[f64], out: &mut [f64]) {
    let (t2, t3) = (theta * theta, theta * theta * theta);
    let (a0, b0, a1, b1) = (2.0 * t3 - 3.0 * t2 + 1.0, t3 - 2.0 * t2 + theta, -2.0 * t3 + 3.0 * t2, t3 - t2);
    for i in 0..x0.len() {
        out[i] = a0 * x0[i] + a1 * x1[i] + h * (b0 * f0[i] + b1 * f1[i]);
    }
}

const C: [f64; 7] = [0.0, 0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [0.2, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0],
    [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0],
    [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0],
];
/// Fifth-order weights minus fourth-order weights: the error estimate.
const E: [f64; 7] =
    [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0];
/// Dense-output coefficients (Hairer, Nørsett & Wanner, `contd5`).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// One Dormand–Prince attempt of size `h` from (t, x) with modes frozen; `w.k[0]` holds the
/// rate at (t, x). The candidate state goes to `w.y1`, its rate to `w.k[6]` and its signals
/// to `w.v`. Returns the scaled error norm (accept when ≤ 1).
#[allow(clippy::too_many_arguments)]
pub(crate) fn dopri_step(
    p: &Program,
    t: f64,
    h: f64,
    x: &[f64],
    w: &mut Work,
    modes: &Modes,
    held: &[f64],
    rtol: f64,
    atol: f64,
) -> f64 {
    let n = x.len();
    for s in 1..7 {
        for i in 0..n {
            let mut acc = 0.0;
            for (j, a) in A[s].iter().enumerate().take(s) {
                acc += a * w.k[j][i];
            }
            w.xt[i] = x[i] + h * acc;
        }
        // The last stage is at the step's end, whose signals the run reads.
        if s == 6 {
            p.eval(t + C[s] * h, t, &w.xt, &mut w.v, &mut w.k[s], modes, held);
        } else {
            p.rates(t + C[s] * h, t, &w.xt, &mut w.v, &mut w.k[s], modes, held);
        }
    }
    // The seventh stage is evaluated at the fifth-order solution itself (FSAL).
    w.y1.copy_from_slice(&w.xt);
    if n == 0 {
        return 0.0;
    }
    let mut acc = 0.0;
    for i in 0..n {
        let mut e = 0.0;
        for (j, ej) in E.iter().enumerate() {
            e += ej * w.k[j][i];
        }
        let scale = atol + rtol * x[i].abs().max(w.y1[i].abs());
        acc += (h * e / scale).powi(2);
    }
    (acc / n as f64).sqrt()
}

/// The state at fraction θ ∈ [0, 1] of the last Dormand–Prince step (fourth-order dense output).
pub(crate) fn dopri_dense(h: f64, theta: f64, x0: &[f64], w: &Work, out: &mut [f64]) {
    let s = 1.0 - theta;
    for i in 0..x0.len() {
        let y0 = x0[i];
        let dy = w.y1[i] - y0;
        let bspl = h * w.k[0][i] - dy;
        let r4 = dy - h * w.k[6][i] - bspl;
        let mut r5 = 0.0;
        for (j, d) in D.iter().enumerate() {
            r5 += d * w.k[j][i];
        }
        r5 *= h;
        out[i] = y0 + theta * (dy + s * (bspl + theta * (r4 + s * r5)));
    }
}
