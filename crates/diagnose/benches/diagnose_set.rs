//! Diagnosing a 6-run set (10 s each, 100 Hz, θ, θ̇, P_L) with the whole catalogue, against
//! one simulation of the same set, and a 3-run set to see how the cost grows with the runs.
//! `cargo bench -p patchboard-diagnose --bench diagnose_set`

use patchboard_diagnose::recordings::{Command, Manifest, ManifestRun};
use patchboard_diagnose::simulate::Model;
use patchboard_diagnose::{diagnose, synth, Options, SynthOptions};
use patchboard_engine::PotMode;
use patchboard_patch::Patch;
use std::path::Path;
use std::time::Instant;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../patches");
    let mut hidden = Patch::load(&root.join("fig4-baseline.yaml")).unwrap();
    hidden.apply_mod(&root.join("hypotheses/rate_damping.yaml")).unwrap();
    hidden.set("rd_c", "80000").unwrap();
    let base = Patch::load(&root.join("fig4-baseline.yaml")).unwrap();
    let orders = [(35.0, 1.0), (-20.0, 1.0), (10.0, 1.0), (35.0, 0.6), (-15.0, 0.6), (5.0, 0.25)];
    let quiet = |_: usize, _: usize, _: &str| {};
    let opts = Options {
        catalogue: root.join("hypotheses"),
        pots: PotMode::Settings,
        threshold: 10.0,
        ambiguity: 6.0,
        progress: &quiet,
    };
    println!("threads: {}", rayon::current_num_threads());
    let mut per_run = Vec::new();
    for n in [3usize, 6] {
        let manifest = Manifest {
            units: Default::default(),
            channels: vec!["theta".into(), "theta_dot".into(), "p_l".into()],
            runs: orders[..n]
                .iter()
                .enumerate()
                .map(|(i, (o, v))| ManifestRun {
                    name: format!("r{i}"),
                    file: None,
                    speed_ratio: *v,
                    command: Command { steps: vec![(0.5, *o)] },
                    duration: Some(10.0),
                })
                .collect(),
        };
        let set = synth(&hidden, &manifest, &SynthOptions { noise: 0.01, seed: 1, ..SynthOptions::default() }).unwrap();
        let model = Model::new(&base, &[], Path::new("."), PotMode::Settings).unwrap();
        let reps = 10;
        let t0 = Instant::now();
        for _ in 0..reps {
            std::hint::black_box(model.simulate(&set.runs, &[]).unwrap());
        }
        let one = t0.elapsed().as_secs_f64() / reps as f64;
        let t1 = Instant::now();
        let d = diagnose(&base, &set, &opts).unwrap();
        let wall = t1.elapsed().as_secs_f64();
        println!(
            "{n} runs × 10 s at 100 Hz: one simulation of the set {:.1} ms; diagnosis {wall:.1} s = {:.0} simulations of the set; verdict {} ({})",
            one * 1e3,
            wall / one,
            d.verdict.as_str(),
            d.causes.iter().map(|h| h.id).collect::<Vec<_>>().join(", ")
        );
        per_run.push(wall / n as f64);
    }
    println!(
        "diagnosis time per run: 3 runs {:.2} s, 6 runs {:.2} s (ratio {:.2}; 1.00 is linear)",
        per_run[0],
        per_run[1],
        per_run[1] / per_run[0]
    );
}
