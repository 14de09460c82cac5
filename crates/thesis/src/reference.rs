//! Equations 1–13 of the thesis written directly in physical units (not a patch), stepped
//! with the same method as the machine: classical RK4 on a grid of `dt`, every discrete
//! branch held through a step, and a branch change located on the step's cubic Hermite
//! interpolant, the step then taken again to that instant. Constants are Table I's; the
//! reading choices are the reference page's.
//!
//! The branches are the discontinuities of the equations: the sign of z″ in eq. 5, the four
//! tests of eq. 9 (|θ̇| > ε, sgn θ̇, sgn T_d, |T_d| > T_s) and the spool resting on a stop
//! (eq. 2). The modifications add no branch of their own: Karnopp's stick band is eq. 9's
//! (|θ̇| ≤ ε and |T_d| ≤ T_s), and the unequal-area ram switches with sgn z″.

/// The modifications the reference knows: torques (in-lbf) added to T_d, the friction, the
/// continuity equation as first communicated or as written, and chapter IV's recommendations.
#[derive(Debug, Clone, Copy)]
pub struct Mods {
    /// Viscous damping c in in-lbf per deg/s (Figure 10: c = 100·I·a33).
    pub damping: f64,
    /// Still-water drag coefficient in in-lbf per (deg/s)² (Figure 16).
    pub drag: f64,
    /// T_F = 0 (Figure 9).
    pub frictionless: bool,
    /// Karnopp's stick: inside eq. 9's stick band the rate is driven to zero at this rate
    /// (1/s), θ̈ = −k·θ̇, instead of frozen; 0 is eq. 9 as written.
    pub karnopp: f64,
    /// Pots 10 and 11 as first communicated: K6 alone in place of K6 + A²/K12 (the gain of
    /// 20 on pot 11 and its halved expression cancel).
    pub pots_as_sent: bool,
    /// Eq. 7 as written, Q = −A·ẏ + K6·Ṗ_L: the ram's displacement flow A·L·cosθ·θ̇ enters
    /// Ṗ_L with the wrong sign (the denominators stay as the pots have them).
    pub eq7_as_written: bool,
    /// Area ratio φ = A/A_rod-side of an uncompensated ram (1: the compensated baseline).
    pub area_ratio: f64,
    /// A second-order spool stage; `None` is eq. 2 (ż = K4·x).
    pub spool: Option<Spool>,
}

impl Default for Mods {
    fn default() -> Mods {
        Mods {
            damping: 0.0,
            drag: 0.0,
            frictionless: false,
            karnopp: 0.0,
            pots_as_sent: false,
            eq7_as_written: false,
            area_ratio: 1.0,
            spool: None,
        }
    }
}

/// The spool's velocity following the pilot stage's K4·x through two equal lags 1/ω (a
/// critically damped second-order stage), a share `share` of ż taken through it:
/// ż = K4·[(1 − share)·x + share·x_max·x₂], ẋ₁ = ω·(x/x_max − x₁), ẋ₂ = ω·(x₁ − x₂).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spool {
    /// ω in rad/s.
    pub omega: f64,
    /// 0: eq. 2; 1: the whole spool velocity through the second-order stage.
    pub share: f64,
}

pub struct Gear {
    pub theta0: f64,
    pub speed_ratio: f64,
    pub mods: Mods,
}

const A: f64 = 80.0;
const C_D: f64 = 0.05;
const DB: f64 = 0.05;
const I: f64 = 9100.0;
const K1: f64 = 0.6;
const K2: f64 = 110.0;
const K3: f64 = 5.0;
const K4: f64 = 375.0;
const K6: f64 = 0.015;
const K7: f64 = 1.5;
const K8: f64 = 2.5;
const K9: f64 = 30000.0;
const K10: f64 = 150000.0;
const K11: f64 = 3000.0;
const K12: f64 = 800000.0;
const L: f64 = 30.0;
const P_MAX: f64 = 6000.0;
const PS: f64 = 3000.0;
const Q_MAX: f64 = 278.86;
const R: f64 = 18.0;
const T_HMAX: f64 = 3.93e6;
const W: f64 = 25000.0;
const X_MAX: f64 = 0.002;
const Y_MAX: f64 = 17.0;
const Z_MAX: f64 = 0.5;
const THETA_MAX: f64 = 35.0;
/// ε of eq. 9: 0.01 °/s, pot 24 = .0010 as Table II prints it (the reference page, eq. 9).
pub const EPS: f64 = 0.01;
const K_C: f64 = 0.99;

/// State: [z (in), P_L (psi), θ̇ (deg/s), θ (deg), x₁, x₂ (the second-order spool's lags, in
/// units of x_max; at rest when there is none)].
pub type State = [f64; 6];

/// The branches held through a step: sgn z″, |θ̇| > ε, sgn θ̇, sgn T_d, |T_d| > T_s (each
/// true for +), and the spool's stop (−1, 0, +1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Branches {
    pub z2_positive: bool,
    pub moving: bool,
    pub w_positive: bool,
    pub td_positive: bool,
    pub breaks_away: bool,
    pub spool_stop: i8,
}

/// What the equations compute at a state besides its rates: the quantities the branches
/// are decided from.
struct Point {
    rates: State,
    /// ż before the stops.
    zdot: f64,
    z2: f64,
    t_d: f64,
    t_s: f64,
}

fn sgn(positive: bool) -> f64 {
    if positive {
        1.0
    } else {
        -1.0
    }
}

impl Gear {
    fn point<const X: bool>(&self, s: &State, b: &Branches) -> Point {
        let [z, p_l, w, th, x1, x2] = *s;
        let m = &self.mods;
        let rad = th.to_radians();
        // eq. 6, eq. 1
        let y = L * rad.sin() + A * p_l / K12;
        let x = ((K1 * THETA_MAX * (self.theta0 / THETA_MAX - y / Y_MAX) - K3 * z) / K2).clamp(-X_MAX, X_MAX);
        // eq. 2, or the second-order spool stage
        let (zdot, lags) = match m.spool.filter(|_| X) {
            None => (K4 * x, [0.0, 0.0]),
            Some(sp) => (
                K4 * ((1.0 - sp.share) * x + sp.share * X_MAX * x2),
                [sp.omega * (x / X_MAX - x1), sp.omega * (x1 - x2)],
            ),
        };
        // eqs. 3–5 (an unequal-area ram: the supply term is Ps/φ while retracting, and the
        // flow gain √(2φ³/(1 + φ³)); both 1 at φ = 1)
        let zn = z / Z_MAX;
        let z1 = if zn > DB {
            zn - DB
        } else if zn < -DB {
            zn + DB
        } else {
            0.0
        };
        let z2 = 0.5 * z1 + 0.5 * z1 * z1.abs();
        let phi = m.area_ratio;
        let (supply, gain) = if !X || phi == 1.0 {
            (PS, 1.0)
        } else {
            (if b.z2_positive { PS } else { PS / phi }, (2.0 * phi.powi(3) / (1.0 + phi.powi(3))).sqrt())
        };
        let delta = supply - sgn(b.z2_positive) * p_l;
        let q = gain * Q_MAX / P_MAX.sqrt() * z2 * delta.signum() * delta.abs().sqrt();
        // eq. 7a (or as first communicated, or as written)
        let compliance = if X && m.pots_as_sent { K6 } else { K6 + A * A / K12 };
        let ram = A * L * rad.cos() * w * std::f64::consts::PI / 180.0;
        let pdot = (q - if X && m.eq7_as_written { -ram } else { ram }) / compliance;
        // eqs. 10–13
        let tn = th / THETA_MAX;
        let t_p = L * A * p_l * rad.cos();
        let t_h = T_HMAX * self.speed_ratio.powi(2) * (K7 * tn - K8 * tn * tn.abs());
        let t_mod = -m.damping * w - m.drag * w * w.abs();
        let t_d = t_p + t_h + t_mod;
        let t_s = C_D * R * ((W + K9 * th.abs()).powi(2) + (K11 * th.abs() + A * p_l.abs()).powi(2)).sqrt() + K10;
        // eq. 9
        let t_f = if m.frictionless {
            0.0
        } else if b.moving {
            -K_C * t_s * sgn(b.w_positive)
        } else if !b.breaks_away {
            -t_d
        } else {
            -t_s * sgn(b.td_positive)
        };
        // Karnopp: stuck, the rate is driven to zero instead of frozen.
        let stick = if X && !b.moving && !b.breaks_away { -m.karnopp * w } else { 0.0 };
        let spool = if b.spool_stop != 0 { 0.0 } else { zdot };
        // eq. 8, θ̈ in deg/s²
        Point { rates: [spool, pdot, (t_d + t_f) / I + stick, w, lags[0], lags[1]], zdot, z2, t_d, t_s }
    }

    /// The state rates [ż, Ṗ_L, θ̈, θ̇, ẋ₁, ẋ₂] with the branches held.
    pub fn rates(&self, s: &State, b: &Branches) -> State {
        if self.extended() {
            self.rates_of::<true>(s, b)
        } else {
            self.rates_of::<false>(s, b)
        }
    }

    fn rates_of<const X: bool>(&self, s: &State, b: &Branches) -> State {
        self.point::<X>(s, b).rates
    }

    /// The branches the state calls for.
    pub fn branches(&self, s: &State, now: &Branches) -> Branches {
        if self.extended() {
            self.branches_of::<true>(s, now)
        } else {
            self.branches_of::<false>(s, now)
        }
    }

    fn branches_of<const X: bool>(&self, s: &State, now: &Branches) -> Branches {
        let pt = self.point::<X>(s, now);
        let [z, _, w, ..] = *s;
        let spool_stop = if z >= Z_MAX && pt.zdot > 0.0 {
            1
        } else if z <= -Z_MAX && pt.zdot < 0.0 {
            -1
        } else {
            0
        };
        Branches {
            z2_positive: pt.z2 > 0.0,
            moving: w.abs() > EPS,
            w_positive: w > 0.0,
            td_positive: pt.t_d > 0.0,
            breaks_away: pt.t_d.abs() > pt.t_s,
            spool_stop,
        }
    }

    fn rk4<const X: bool>(&self, s: &State, k1: &State, h: f64, b: &Branches) -> State {
        let add = |a: &State, k: &State, h: f64| -> State { std::array::from_fn(|i| a[i] + h * k[i]) };
        let k2 = self.rates_of::<X>(&add(s, k1, 0.5 * h), b);
        let k3 = self.rates_of::<X>(&add(s, &k2, 0.5 * h), b);
        let k4 = self.rates_of::<X>(&add(s, &k3, h), b);
        let mut out: State = std::array::from_fn(|i| s[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
        out[0] = out[0].clamp(-Z_MAX, Z_MAX);
        out
    }

    /// Samples [t, θ, θ̇, P_L, z] every `sample` s up to `t_end`, RK4 at step `dt`; `sample`
    /// must be a multiple of `dt`. Branch changes are located to 10⁻¹² of the run, as the
    /// engine locates mode changes.
    pub fn run(&self, t_end: f64, dt: f64, sample: f64) -> Vec<[f64; 5]> {
        self.run_located(t_end, dt, sample, 1e-12 * t_end.max(1.0))
    }

    /// [`Gear::run`] with branch changes located to `tol` seconds: how much the answer depends
    /// on where within its tolerance a change is placed (the conditioning of a run).
    pub fn run_located(&self, t_end: f64, dt: f64, sample: f64, tol: f64) -> Vec<[f64; 5]> {
        if self.extended() {
            self.run_with::<true>(t_end, dt, sample, tol)
        } else {
            self.run_with::<false>(t_end, dt, sample, tol)
        }
    }

    /// Whether any modification beyond the torques and T_F = 0 is on: the plain equations are
    /// compiled without them (`X = false`), so the benchmark's hand-written side pays nothing
    /// for the cases it does not run.
    fn extended(&self) -> bool {
        let m = &self.mods;
        m.karnopp != 0.0 || m.pots_as_sent || m.eq7_as_written || m.area_ratio != 1.0 || m.spool.is_some()
    }

    fn run_with<const X: bool>(&self, t_end: f64, dt: f64, sample: f64, tol: f64) -> Vec<[f64; 5]> {
        let mut s: State = [0.0; 6];
        let per = (sample / dt).round() as u64;
        let steps = (t_end / dt).round() as u64;
        let mut b = self.settle::<X>(&s, Branches::default());
        let mut out = vec![[0.0, s[3], s[2], s[1], s[0]]];
        let mut t = 0.0;
        for n in 1..=steps {
            let t_grid = n as f64 * dt;
            // Every located branch change within this grid step, then the rest of it.
            while t < t_grid - tol {
                let h = t_grid - t;
                let k1 = self.rates_of::<X>(&s, &b);
                let s1 = self.rk4::<X>(&s, &k1, h, &b);
                if self.branches_of::<X>(&s1, &b) == b {
                    s = s1;
                    t = t_grid;
                    b = self.settle::<X>(&s, b);
                    break;
                }
                let f1 = self.rates_of::<X>(&s1, &b);
                let (mut lo, mut hi) = (0.0f64, 1.0f64);
                while (hi - lo) * h > tol {
                    let mid = 0.5 * (lo + hi);
                    if self.branches_of::<X>(&hermite(h, mid, &s, &k1, &s1, &f1), &b) != b {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                if hi < 1.0 && self.branches_of::<X>(&self.rk4::<X>(&s, &k1, hi * h, &b), &b) == b {
                    // The interpolant crossed where RK4's own solution does not: the change is
                    // sought again on RK4's solution, from there to the step's end (as the
                    // engine does).
                    let mut lo = hi;
                    hi = 1.0;
                    while (hi - lo) * h > tol {
                        let mid = 0.5 * (lo + hi);
                        if self.branches_of::<X>(&self.rk4::<X>(&s, &k1, mid * h, &b), &b) != b {
                            hi = mid;
                        } else {
                            lo = mid;
                        }
                    }
                }
                if hi >= 1.0 {
                    s = s1;
                    t = t_grid;
                } else {
                    s = self.rk4::<X>(&s, &k1, hi * h, &b);
                    t += hi * h;
                }
                b = self.settle::<X>(&s, b);
            }
            if n % per == 0 {
                out.push([n as f64 * dt, s[3], s[2], s[1], s[0]]);
            }
        }
        out
    }

    /// The branches at `s`, decided again until they agree with what they produce.
    fn settle<const X: bool>(&self, s: &State, mut b: Branches) -> Branches {
        for _ in 0..8 {
            let next = self.branches_of::<X>(s, &b);
            if next == b {
                break;
            }
            b = next;
        }
        b
    }
}

/// The cubic Hermite interpolant at fraction θ of a step of size h from (s0, f0) to (s1, f1).
fn hermite(h: f64, theta: f64, s0: &State, f0: &State, s1: &State, f1: &State) -> State {
    let (t2, t3) = (theta * theta, theta * theta * theta);
    let (a0, b0, a1, b1) = (2.0 * t3 - 3.0 * t2 + 1.0, t3 - 2.0 * t2 + theta, -2.0 * t3 + 3.0 * t2, t3 - t2);
    std::array::from_fn(|i| a0 * s0[i] + a1 * s1[i] + h * (b0 * f0[i] + b1 * f1[i]))
}
