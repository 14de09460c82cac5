//! Equations 1–13 of the thesis written directly in physical units (not a patch), stepped
//! with the same classical RK4 at the same step, as the reference the Figure 4 patch must
//! reproduce. Constants are Table I's; the reading choices are the reference page's.

/// The modifications the reference knows, as torques (in-lbf) added to T_d.
#[derive(Debug, Clone, Copy, Default)]
pub struct Mods {
    /// Viscous damping c in in-lbf per deg/s (Figure 10: c = 100·I·a33).
    pub damping: f64,
    /// Still-water drag coefficient in in-lbf per (deg/s)² (Figure 16).
    pub drag: f64,
    /// T_F = 0 (Figure 9).
    pub frictionless: bool,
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
const EPS: f64 = 0.02;
const K_C: f64 = 0.99;

/// State: [z (in), P_L (psi), θ̇ (deg/s), θ (deg)].
pub type State = [f64; 4];

impl Gear {
    /// The state rates: [ż, Ṗ_L, θ̈, θ̇], with the spool held (ż = 0) when `on_stop`.
    pub fn rates(&self, s: &State, on_stop: bool) -> State {
        let [z, p_l, w, th] = *s;
        let rad = th.to_radians();
        // eq. 6, eq. 1
        let y = L * rad.sin() + A * p_l / K12;
        let x = ((K1 * THETA_MAX * (self.theta0 / THETA_MAX - y / Y_MAX) - K3 * z) / K2).clamp(-X_MAX, X_MAX);
        // eq. 2: the spool on its stops
        let zdot = if on_stop { 0.0 } else { K4 * x };
        // eqs. 3–5
        let zn = z / Z_MAX;
        let z1 = if zn > DB {
            zn - DB
        } else if zn < -DB {
            zn + DB
        } else {
            0.0
        };
        let z2 = 0.5 * z1 + 0.5 * z1 * z1.abs();
        let sgn = |v: f64| if v > 0.0 { 1.0 } else { -1.0 };
        let delta = PS - sgn(z2) * p_l;
        let q = Q_MAX / P_MAX.sqrt() * z2 * delta.signum() * delta.abs().sqrt();
        // eq. 7a
        let pdot = (q - A * L * rad.cos() * w * std::f64::consts::PI / 180.0) / (K6 + A * A / K12);
        // eqs. 10–13
        let tn = th / THETA_MAX;
        let t_p = L * A * p_l * rad.cos();
        let t_h = T_HMAX * self.speed_ratio.powi(2) * (K7 * tn - K8 * tn * tn.abs());
        let t_mod = -self.mods.damping * w - self.mods.drag * w * w.abs();
        let t_d = t_p + t_h + t_mod;
        let t_s = C_D * R * ((W + K9 * th.abs()).powi(2) + (K11 * th.abs() + A * p_l.abs()).powi(2)).sqrt() + K10;
        // eq. 9
        let t_f = if self.mods.frictionless {
            0.0
        } else if w.abs() > EPS {
            -K_C * t_s * sgn(w)
        } else if t_d.abs() < t_s {
            -t_d
        } else {
            -t_s * sgn(t_d)
        };
        // eq. 8, θ̈ in deg/s²
        [zdot, pdot, (t_d + t_f) / I, w]
    }

    /// Samples [t, θ, θ̇, P_L, z] every `sample` s up to `t_end`, RK4 at step `dt`.
    pub fn run(&self, t_end: f64, dt: f64, sample: f64) -> Vec<[f64; 5]> {
        let mut s: State = [0.0; 4];
        let per = (sample / dt).round() as usize;
        let steps = (t_end / dt).round() as usize;
        let mut out = vec![[0.0, s[3], s[2], s[1], s[0]]];
        let add = |a: &State, k: &State, h: f64| -> State { std::array::from_fn(|i| a[i] + h * k[i]) };
        for n in 1..=steps {
            // The spool rests on a stop for the whole step when it starts there pushing out.
            let mut k1 = self.rates(&s, false);
            let on_stop = (s[0] >= Z_MAX && k1[0] > 0.0) || (s[0] <= -Z_MAX && k1[0] < 0.0);
            if on_stop {
                k1[0] = 0.0;
            }
            let k2 = self.rates(&add(&s, &k1, 0.5 * dt), on_stop);
            let k3 = self.rates(&add(&s, &k2, 0.5 * dt), on_stop);
            let k4 = self.rates(&add(&s, &k3, dt), on_stop);
            s = std::array::from_fn(|i| s[i] + dt / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]));
            s[0] = s[0].clamp(-Z_MAX, Z_MAX);
            if n % per == 0 {
                out.push([n as f64 * dt, s[3], s[2], s[1], s[0]]);
            }
        }
        out
    }
}
