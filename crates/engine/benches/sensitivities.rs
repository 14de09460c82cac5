//! What a Jacobian costs: the Figure 4 patch for 10 s of a 35° order (RK4, dt = 0.5 ms,
//! recorded every 10 ms) with its sensitivities to four pots stepped alongside the run
//! (`Machine::run_sensitive`), against the five runs that forward differences take (the run
//! and one per pot), and against the run alone; then with 2, 3, 6, 10 and 20 pots' (a Jacobian of
//! the size a diagnosis of many parameters takes), each stage's derivative chained through the
//! blocks and by differences of each direction's program (`Way`), against the run alone; and
//! all 33 pots chained (the diagnosis's pot screen), against forward differences of runs.

use criterion::{criterion_group, criterion_main, Criterion};
use patchboard_engine::{BuildOptions, Machine, Run, RunConfig, Way};
use patchboard_patch::{InputValue, Patch};
use std::hint::black_box;
use std::path::Path;

const POTS: [&str; 4] = ["pot1", "pot4", "pot7", "pot24"];
const TWENTY: [&str; 20] = [
    "pot1", "pot2", "pot3", "pot4", "pot5", "pot6", "pot7", "pot8", "pot9", "pot10", "pot11", "pot12", "pot13",
    "pot14", "pot15", "pot16", "pot17", "pot18", "pot24", "pot25",
];

fn bench(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../patches/fig4-baseline.yaml");
    let patch = Patch::load(&path).expect("the Figure 4 patch loads");
    let m = Machine::build(&patch, &BuildOptions::default()).expect("it builds");
    assert!(m.program().is_native(), "this host should run native code");
    let cfg = RunConfig { t_end: 10.0, dt: 5e-4, sample: 0.01, ..RunConfig::default() };
    let shifted = moved(&m, &POTS, 1.0 + 1e-6);
    let mut g = c.benchmark_group("fig4_jacobian_4_pots");
    g.sample_size(10);
    g.bench_function("run_alone", |b| b.iter(|| black_box(m.run(black_box(&cfg)).expect("runs"))));
    g.bench_function("sensitivities", |b| b.iter(|| black_box(m.run_sensitive(black_box(&cfg), &POTS).expect("runs"))));
    g.bench_function("forward_differences", |b| b.iter(|| black_box(forward(&m, &shifted, &cfg))));
    g.finish();
    // Both ways a stage's derivative is taken, around where the cheaper changes, and at twenty.
    for n in [2, 3, 6, 10, 20] {
        let mut g = c.benchmark_group(format!("fig4_jacobian_{n}_pots"));
        g.sample_size(10);
        g.bench_function("run_alone", |b| b.iter(|| black_box(m.run(black_box(&cfg)).expect("runs"))));
        for (name, way) in [("chained", Way::Chained), ("differenced", Way::Differenced)] {
            g.bench_function(name, |b| {
                b.iter(|| black_box(m.run_sensitive_by(black_box(&cfg), &TWENTY[..n], way).expect("runs")))
            });
        }
        g.finish();
    }
    // Every pot (33), what the diagnosis's pot screen asks for: chained, against the forward
    // differences of whole runs the screen took before (the run and one a pot).
    let all: Vec<String> = m.pot_settings().into_iter().map(|(id, _)| id).collect();
    let all: Vec<&str> = all.iter().map(String::as_str).collect();
    let moved = moved(&m, &all, 0.99);
    let mut g = c.benchmark_group("fig4_jacobian_all_pots");
    g.sample_size(10);
    g.bench_function("run_alone", |b| b.iter(|| black_box(m.run(black_box(&cfg)).expect("runs"))));
    g.bench_function("chained", |b| {
        b.iter(|| black_box(m.run_sensitive_by(black_box(&cfg), &all, Way::Chained).expect("runs")))
    });
    g.bench_function("forward_differences", |b| b.iter(|| black_box(forward(&m, &moved, &cfg))));
    g.finish();
}

/// `m` with each pot of `pots` in turn set to `factor` times its dial.
fn moved(m: &Machine, pots: &[&str], factor: f64) -> Vec<Machine> {
    let set = |p: &&str| {
        let mut q = m.clone();
        q.set(p, InputValue::Number(q.number(p).unwrap() * factor)).unwrap();
        q
    };
    pots.iter().map(set).collect()
}

/// What forward differences of whole runs simulate: the run, and each moved machine's.
fn forward(m: &Machine, moved: &[Machine], cfg: &RunConfig) -> (Run, Vec<Run>) {
    (m.run(cfg).expect("runs"), moved.iter().map(|q| q.run(cfg).expect("runs")).collect())
}

criterion_group!(benches, bench);
criterion_main!(benches);
