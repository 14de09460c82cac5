//! What chained sensitivities cost on the Figure 4 patch (10 s of a 35° order at dt = 0.5 ms,
//! recorded every 10 ms), as the best of 40 in-process rounds, every job once in each round:
//! the run alone, all 33 pots chained and differenced, and the first N of twenty pots chained
//! for each N given.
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

/// The shortest of 40 rounds of each of `jobs` jobs (`job(i)` runs the i-th), in ms, the jobs
/// taken in turn within each round: on a machine whose speed moves with its load, every job
/// meets the same moments.
fn best(jobs: usize, mut job: impl FnMut(usize)) -> Vec<f64> {
    let mut best = vec![f64::INFINITY; jobs];
    for _ in 0..40 {
        for (i, b) in best.iter_mut().enumerate() {
            let t = Instant::now();
            job(i);
            *b = b.min(t.elapsed().as_secs_f64() * 1e3);
        }
    }
    best
}

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../patches/fig4-baseline.yaml");
    let patch = Patch::load(&path).expect("the Figure 4 patch loads");
    let m = Machine::build(&patch, &BuildOptions::default()).expect("it builds");
    let cfg = RunConfig { t_end: 10.0, dt: 5e-4, sample: 0.01, ..RunConfig::default() };
    let all: Vec<String> = m.pot_settings().into_iter().map(|(id, _)| id).collect();
    let all: Vec<&str> = all.iter().map(String::as_str).collect();
    // Each job after the run alone: its name, the pots and the way.
    let mut jobs: Vec<(String, Vec<&str>, Way)> =
        [Way::Chained, Way::Differenced].map(|w| (format!("all {} pots, {w:?}", all.len()), all.clone(), w)).into();
    for arg in std::env::args().skip(1) {
        let n = arg.parse::<usize>().ok().filter(|n| (1..=20).contains(n)).expect("a number of pots from 1 to 20");
        jobs.push((format!("{n} pots chained"), TWENTY[..n].to_vec(), Way::Chained));
    }
    let times = best(1 + jobs.len(), |i| match i {
        0 => drop(m.run(&cfg).expect("runs")),
        i => drop(m.run_sensitive_by(&cfg, &jobs[i - 1].1, jobs[i - 1].2).expect("runs")),
    });
    println!("the run alone: {:.2} ms", times[0]);
    for ((name, _, _), t) in jobs.iter().zip(&times[1..]) {
        println!("{name}: {t:.1} ms ({:.1} runs)", t / times[0]);
    }
}
