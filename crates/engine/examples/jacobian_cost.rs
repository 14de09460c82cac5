//! What chained sensitivities cost on the Figure 4 patch (10 s of a 35° order at dt = 0.5 ms,
//! recorded every 10 ms), as the best of 40 in-process repetitions: the run alone, all 33
//! pots chained and differenced, and the first N of twenty pots chained for each N given.
//! Best-of times are what a busy two-core machine can compare from build to build, where a
//! criterion median moves with the load (`benches/sensitivities.rs` is the criterion bench).
//!
//! ```sh
//! cargo run --release -p patchboard-engine --example jacobian_cost -- 1 3 6 20
//! ```

use patchboard_engine::{BuildOptions, Machine, RunConfig, Way};
use patchboard_patch::Patch;
use std::time::Instant;

const TWENTY: [&str; 20] = [
    "pot1", "pot2", "pot3", "pot4", "pot5", "pot6", "pot7", "pot8", "pot9", "pot10", "pot11", "pot12", "pot13",
    "pot14", "pot15", "pot16", "pot17", "pot18", "pot24", "pot25",
];

/// The shortest of 40 calls of `f`, in ms.
fn best<F: FnMut()>(mut f: F) -> f64 {
    let once = |f: &mut F| {
        let t = Instant::now();
        f();
        t.elapsed().as_secs_f64() * 1e3
    };
    (0..40).map(|_| once(&mut f)).fold(f64::INFINITY, f64::min)
}

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../patches/fig4-baseline.yaml");
    let patch = Patch::load(&path).expect("the Figure 4 patch loads");
    let m = Machine::build(&patch, &BuildOptions::default()).expect("it builds");
    let cfg = RunConfig { t_end: 10.0, dt: 5e-4, sample: 0.01, ..RunConfig::default() };
    let run = best(|| drop(m.run(&cfg).expect("runs")));
    println!("the run alone: {run:.2} ms");
    let all: Vec<String> = m.pot_settings().into_iter().map(|(id, _)| id).collect();
    let all: Vec<&str> = all.iter().map(String::as_str).collect();
    for way in [Way::Chained, Way::Differenced] {
        let t = best(|| drop(m.run_sensitive_by(&cfg, &all, way).expect("runs")));
        println!("all {} pots, {way:?}: {t:.1} ms ({:.1} runs)", all.len(), t / run);
    }
    for arg in std::env::args().skip(1) {
        let n = arg.parse::<usize>().ok().filter(|n| (1..=20).contains(n)).expect("a number of pots from 1 to 20");
        let t = best(|| drop(m.run_sensitive_by(&cfg, &TWENTY[..n], Way::Chained).expect("runs")));
        println!("{n} pots chained: {t:.1} ms ({:.1} runs)", t / run);
    }
}
