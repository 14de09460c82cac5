use patchboard_engine::{BuildOptions, Machine, RunConfig, Way};
use patchboard_patch::Patch;
use std::time::Instant;
const TWENTY: [&str; 20] = [
    "pot1", "pot2", "pot3", "pot4", "pot5", "pot6", "pot7", "pot8", "pot9", "pot10", "pot11", "pot12", "pot13",
    "pot14", "pot15", "pot16", "pot17", "pot18", "pot24", "pot25",
];
fn best<F: FnMut()>(mut f: F) -> f64 {
    (0..40)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}
fn main() {
    let patch = Patch::load(std::path::Path::new("patches/fig4-baseline.yaml")).unwrap();
    let m = Machine::build(&patch, &BuildOptions::default()).unwrap();
    let cfg = RunConfig { t_end: 10.0, dt: 5e-4, sample: 0.01, ..RunConfig::default() };
    let run = best(|| {
        m.run(&cfg).unwrap();
    });
    print!("run {run:.2} ms;");
    let all: Vec<String> = m.pot_settings().into_iter().map(|(id, _)| id).collect();
    let all: Vec<&str> = all.iter().map(String::as_str).collect();
    for way in [Way::Chained, Way::Differenced] {
        let t = best(|| {
            m.run_sensitive_by(&cfg, &all, way).unwrap();
        });
        print!(" all {} {way:?}: {t:.1} ms ({:.1} runs);", all.len(), t / run);
    }
    for n in std::env::args().skip(1).map(|a| a.parse::<usize>().unwrap()) {
        let t = best(|| {
            m.run_sensitive_by(&cfg, &TWENTY[..n], Way::Chained).unwrap();
        });
        print!(" {n}: {t:.1} ms ({:.1} runs);", t / run);
    }
    println!();
}
