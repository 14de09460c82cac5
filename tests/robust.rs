//! Whatever text a patch file holds, loading and building it answers with a patch or with
//! diagnostics, never a panic.

use crate::support::patches;
use patchboard_engine::{BuildOptions, Machine, RunConfig};
use patchboard_patch::Patch;
use proptest::prelude::*;

fn never_panics(text: &str) {
    // Inside patches/ so that the parameter file resolves and the build is exercised.
    let path = patches().join("fuzzed.yaml");
    if let Ok(patch) = Patch::parse(text, &path) {
        if let Ok(machine) = Machine::build(&patch, &BuildOptions::default()) {
            let cfg = RunConfig { t_end: 0.05, dt: 1e-3, ..RunConfig::default() };
            let native = machine.run(&cfg);
            // Whatever the patch, native code computes what the interpreter does.
            let interpreted = Machine::build(&patch, &BuildOptions { interpret: true, ..BuildOptions::default() })
                .expect("it built natively")
                .run(&cfg);
            match (native, interpreted) {
                (Ok(a), Ok(b)) => {
                    for (x, y) in a.recording.traces.iter().zip(&b.recording.traces) {
                        for (p, q) in x.iter().zip(y) {
                            assert!(p == q || (p.is_nan() && q.is_nan()), "{p} native, {q} interpreted\n{text}");
                        }
                    }
                }
                (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
                (a, b) => panic!("native {a:?}, interpreted {b:?}\n{text}"),
            }
        }
    }
}

fn figure4() -> String {
    std::fs::read_to_string(patches().join("fig4-baseline.yaml")).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn truncated_patches_never_panic(cut in 0usize..12_000) {
        let text = figure4();
        let cut = text.char_indices().map(|(i, _)| i).take_while(|&i| i <= cut).last().unwrap_or(0);
        never_panics(&text[..cut]);
    }

    #[test]
    fn mutated_patches_never_panic(at in 0usize..12_000, with in "[ -~\n:{}\\[\\],*-]{1,6}") {
        let text = figure4();
        let at = text.char_indices().map(|(i, _)| i).take_while(|&i| i <= at).last().unwrap_or(0);
        let mut mutated = text[..at].to_string();
        mutated.push_str(&with);
        mutated.push_str(&text[at..]);
        never_panics(&mutated);
    }

    #[test]
    fn random_text_never_panics(text in "[ -~\n]{0,400}") {
        never_panics(&text);
    }

    #[test]
    fn random_structures_never_panic(kind in "(pot|summer|integrator|switch|function|command|dead_zone|limiter|sin|track_hold|sample_hold|constant|divider|delay|backlash|noise|and|or|not|flip_flop|max|min|relay)",
                                     key in "(input|inputs|setting|limits|width|control|function|period|value|full_scale_deg|lo|hi|delay|rms|bandwidth|seed|set|reset|initial|ic_input|ic_control|hold|decades|gain)",
                                     value in "(1|-2|0.5|0|x|y|\\[x, y\\]|\\[\\]|\\{\\}|''|\\[1, 2, 3\\]|abs|table|log|exp|tanh|1e-9)") {
        never_panics(&format!("components:\n  x: {{kind: {kind}, {key}: {value}}}\n  y: {{kind: constant, value: 0.5}}\npens:\n  - {{id: x, signal: x}}\n"));
    }

    #[test]
    fn random_wired_structures_never_panic(kind in "(pot|summer|integrator|switch|function|command|dead_zone|limiter|sin|track_hold|sample_hold|constant|divider|delay|backlash|noise|and|or|not|flip_flop|max|min|relay)",
                                     key in "(input|inputs|setting|limits|width|control|function|period|value|full_scale_deg|lo|hi|delay|rms|bandwidth|seed|set|reset|initial|ic_input|ic_control|hold|decades|gain)",
                                     value in "(1|-2|0.5|0|x|y|\\[x, y\\]|\\[\\]|\\{\\}|''|\\[1, 2, 3\\]|abs|table|log|exp|tanh|1e-9)") {
        never_panics(&format!("components:\n  x: {{kind: {kind}, input: y, {key}: {value}}}\n  y: {{kind: constant, value: 0.5}}\npens:\n  - {{id: x, signal: x}}\n"));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// Whatever a recording's CSV or manifest holds, loading it answers with a set or an error.
    #[test]
    fn random_recordings_never_panic(csv in "[ -~\n,]{0,300}", manifest_tail in "[ -~\n:{}\\[\\],]{0,60}") {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("a.csv"), format!("t,theta\n{csv}")).unwrap();
        let manifest = format!("units: {{t: s}}\nruns:\n  - name: a\n    file: a.csv\n    command: {{steps: [[0.5, 35.0]]}}\n{manifest_tail}");
        std::fs::write(dir.path().join("recordings.yaml"), manifest).unwrap();
        let _ = patchboard_diagnose::RecordingSet::load(dir.path());
    }
}

/// Runs `f` on a thread with a small stack, as rayon's workers and the test harness have:
/// a loader that recursed per level of its input would overflow it.
fn on_small_stack(f: impl FnOnce() + Send + 'static) {
    std::thread::Builder::new().stack_size(512 << 10).spawn(f).unwrap().join().unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    /// Nesting of any depth, block or flow, mappings or lists: a tree or a located error.
    #[test]
    fn deep_yaml_never_overflows(levels in prop::collection::vec(0u8..4, 1..20_000)) {
        let mut text = String::from("components:\n  c: {kind: constant, value: 0.5}\npens:\n  - ");
        let mut close = String::new();
        for (i, l) in levels.iter().enumerate() {
            match l {
                0 => text.push_str("- "),
                1 => { text.push('['); close.insert(0, ']'); }
                2 => { text.push_str("{k: "); close.insert(0, '}'); }
                _ => text.push_str(&format!("\n{}k{i}: ", " ".repeat(4 + i % 60))),
            }
        }
        text.push('x');
        text.push_str(&close);
        on_small_stack(move || {
            if let Err(d) = Patch::parse(&text, std::path::Path::new("deep.yaml")) {
                assert!(!d.is_empty() && d.0.iter().all(|d| d.location.line >= 1));
            }
        });
    }

    /// Any arrangement of parentheses, signs, powers, calls and terms: a value or a located
    /// syntax error, never a stack overflow, whatever the length.
    #[test]
    fn deep_expressions_never_overflow(parts in prop::collection::vec(0u8..6, 0..60_000), leaf in "[0-9]{1,3}|x") {
        let mut text = String::new();
        let mut close = String::new();
        for p in &parts {
            match p {
                0 => { text.push('('); close.push(')'); }
                1 => text.push('-'),
                2 => { text.push_str("sqrt("); close.push(')'); }
                3 => text.push_str("2^"),
                4 => text.push_str("1+"),
                _ => text.push_str("3*"),
            }
        }
        text.push_str(&leaf);
        text.push_str(&close);
        on_small_stack(move || {
            if let Ok(e) = patchboard_patch::expr::Expr::parse(&text) {
                let _ = e.eval(&|_| Some(2.0));
            }
        });
    }

    /// A key written twice in any mapping of a patch is always an error, never a silent pick.
    #[test]
    fn a_key_twice_is_never_accepted(key in "(kind|input|setting|value|ic|inputs)", a in "(0\\.5|0\\.25|ref)", b in "(0\\.1|0\\.75|ref)") {
        let text = format!("components:\n  ref: {{kind: constant, value: 1}}\n  p: {{kind: pot, input: ref, setting: 0.5, {key}: {a}, {key}: {b}}}\n");
        let e = Patch::parse(&text, &patches().join("twice.yaml")).unwrap_err();
        prop_assert!(e.to_string().contains(&format!("the key `{key}` is given twice")), "{}", e);
    }
}
