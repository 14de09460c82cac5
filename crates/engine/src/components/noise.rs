//! Noise source, band-limited and seeded: `y(t) = σ/√Q · Σₖ rₖ·B(t/Δ − k)`, with Δ = 1/(2·f_c)
//! (`bandwidth` f_c in Hz, problem time), rₖ independent standard normal numbers drawn from
//! `seed` and k alone, B the cubic B-spline (support 4Δ) and Q = ∫B² = 151/315, so that the
//! mean square is σ² (`rms`). Its spectrum is flat to about f_c/2 and falls as sinc⁸ beyond.
//!
//! `y` is a function of time alone: the same for a seed whatever the step, the method or the
//! recorder, and smooth (C²), so RK4 integrates it at its order. Peaks pass 4σ: with `rms`
//! above 0.25 the overload lamp will light now and then, as on a real noise generator.
//!
//! ```yaml
//! gust: {kind: noise, rms: 0.2, bandwidth: 5, seed: 7}
//! ```

use super::component::{At, Component, Kind, Look};
use crate::build::Ctx;
use crate::signal::Term;

pub const KIND: Kind = Kind {
    name: "noise",
    summary: "band-limited seeded noise of rms σ and bandwidth f_c",
    build,
    ports: &[],
    look: Look::block,
};

#[derive(Debug, Clone, PartialEq)]
pub struct Noise {
    /// σ/√Q.
    pub scale: f64,
    /// 1/Δ = 2·f_c.
    pub rate: f64,
    pub seed: u64,
}

/// ∫B² for the cubic B-spline.
const Q: f64 = 151.0 / 315.0;

/// SplitMix64: a 64-bit hash of `x`.
fn mix(mut x: u64) -> u64 {
    x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    x = (x ^ (x >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    x = (x ^ (x >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    x ^ (x >> 31)
}

impl Component for Noise {
    fn inputs(&self) -> Vec<Term> {
        vec![]
    }
    fn inputs_mut(&mut self) -> Vec<&mut Term> {
        vec![]
    }
    fn value(&self, at: &At) -> f64 {
        self.eval(at.tp)
    }
}

impl Noise {
    /// rₖ: a standard normal number from the seed and k (Box–Muller on two hashed uniforms).
    fn r(&self, k: i64) -> f64 {
        let h = mix(self.seed ^ mix(k as u64));
        let u1 = ((h >> 11) as f64 + 0.5) / (1u64 << 53) as f64;
        let u2 = (mix(h) >> 11) as f64 / (1u64 << 53) as f64;
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    #[inline]
    pub fn eval(&self, tp: f64) -> f64 {
        let s = tp * self.rate;
        let k0 = s.floor();
        let f = s - k0;
        // The four B-spline weights on knots k0 − 1 … k0 + 2.
        let g = 1.0 - f;
        let w = [
            g * g * g / 6.0,
            (3.0 * f * f * f - 6.0 * f * f + 4.0) / 6.0,
            (3.0 * g * g * g - 6.0 * g * g + 4.0) / 6.0,
            f * f * f / 6.0,
        ];
        let k0 = k0 as i64;
        let mut y = 0.0;
        for (j, wj) in w.iter().enumerate() {
            y += wj * self.r(k0 - 1 + j as i64);
        }
        self.scale * y
    }
}

fn build(ctx: &mut Ctx) -> Option<Box<dyn Component>> {
    ctx.keys(&["rms", "bandwidth", "seed", "description"]);
    let rms = ctx.number("rms", None)?;
    let bandwidth = ctx.number("bandwidth", None)?;
    let seed = ctx.number("seed", Some(1.0))?;
    if !(0.0..=1.0).contains(&rms) {
        let at = ctx.field("rms").cloned();
        ctx.error(at.as_ref(), format!("an rms of {rms} is outside [0, 1] machine units"), None);
        return None;
    }
    if !(bandwidth > 0.0 && bandwidth.is_finite()) {
        let at = ctx.field("bandwidth").cloned();
        ctx.error(at.as_ref(), format!("`bandwidth` must be a positive frequency, Hz, not {bandwidth}"), None);
        return None;
    }
    if !(seed >= 0.0 && seed.fract() == 0.0 && seed < 2f64.powi(53)) {
        let at = ctx.field("seed").cloned();
        ctx.error(at.as_ref(), format!("`seed` must be a whole number ≥ 0, not {seed}"), None);
        return None;
    }
    Some(Box::new(Noise { scale: rms / Q.sqrt(), rate: 2.0 * bandwidth, seed: seed as u64 }))
}
