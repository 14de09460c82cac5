//! The docs print what the program prints: every command shown with its output (README.md and
//! docs/*.md) is run and its output compared, and the sweep table of docs/figures.md is
//! measured afresh. A change that moves a documented number fails here until the docs follow.

use crate::support::root;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A fenced block of a Markdown file: the line it starts on, its language, its lines.
struct Block {
    line: usize,
    lang: String,
    lines: Vec<String>,
}

fn blocks(text: &str) -> Vec<Block> {
    let mut out = Vec::new();
    let mut lines = text.lines().enumerate();
    while let Some((n, l)) = lines.next() {
        if let Some(lang) = l.strip_prefix("```") {
            let body: Vec<String> =
                lines.by_ref().take_while(|(_, l)| !l.starts_with("```")).map(|(_, l)| l.into()).collect();
            out.push(Block { line: n + 1, lang: lang.trim().into(), lines: body });
        }
    }
    out
}

/// The commands of a `sh` block: continuation lines joined, comments and blank lines dropped,
/// each split into words (the docs quote with '…' only).
fn commands(block: &Block) -> Vec<Vec<String>> {
    let mut joined = Vec::new();
    let mut current = String::new();
    for l in block.lines.iter().map(|l| l.trim()).filter(|l| !l.is_empty() && !l.starts_with('#')) {
        match l.strip_suffix('\\') {
            Some(head) => current.push_str(head),
            None => {
                current.push_str(l);
                joined.push(std::mem::take(&mut current));
            }
        }
    }
    joined.iter().map(|c| words(c)).collect()
}

fn words(command: &str) -> Vec<String> {
    let mut out = Vec::new();
    let (mut word, mut quoted, mut any) = (String::new(), false, false);
    for c in command.chars() {
        match c {
            '\'' => (quoted, any) = (!quoted, true),
            c if c.is_whitespace() && !quoted => {
                if any || !word.is_empty() {
                    out.push(std::mem::take(&mut word));
                }
                any = false;
            }
            c => word.push(c),
        }
    }
    if any || !word.is_empty() {
        out.push(word);
    }
    out
}

/// The exit codes a documented command may end with: 0, or what it is shown for — 1 (a check
/// that found something: `check --run` with an overload) and 3 (halted on overload) — but never
/// 2, a command the program refuses as written.
fn accepts(code: Option<i32>) -> bool {
    matches!(code, Some(0 | 1 | 3))
}

/// Runs the commands of a block from the repository root, every path an option writes to
/// (`--out`, `--csv`, `--plot`, …) moved into `scratch`, and returns their standard output
/// with the scratch paths written back as the docs wrote them.
fn run_block(commands: &[Vec<String>], scratch: &Path) -> String {
    const WRITES: [&str; 5] = ["--out", "--csv", "--plot", "--json", "--scaling-json"];
    let mut moved: BTreeMap<String, PathBuf> = BTreeMap::new();
    let mut stdout = String::new();
    for words in commands {
        let args: Vec<String> = match words.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
            ["patchboard", rest @ ..] | ["cargo", "run", "--release", "--", rest @ ..] => {
                rest.iter().map(|s| s.to_string()).collect()
            }
            other => panic!("the docs' command {other:?} is not one this test knows how to run"),
        };
        let mut real = Vec::new();
        for (k, a) in args.iter().enumerate() {
            let writes = k > 0 && WRITES.contains(&args[k - 1].as_str());
            if writes && !moved.contains_key(a) {
                moved.insert(a.clone(), scratch.join(format!("{}-{}", moved.len(), a.replace('/', "_"))));
            }
            real.push(moved.get(a).map_or_else(|| a.clone(), |p| p.display().to_string()));
        }
        let out = Command::new(env!("CARGO_BIN_EXE_patchboard")).args(&real).current_dir(root()).output().unwrap();
        assert!(accepts(out.status.code()), "{words:?} failed:\n{}", String::from_utf8_lossy(&out.stderr));
        stdout.push_str(&String::from_utf8_lossy(&out.stdout));
    }
    for (doc, real) in &moved {
        stdout = stdout.replace(&real.display().to_string(), doc);
    }
    stdout
}

/// What no two runs share: wall-clock times ("in 6.9 s" reads "in # s"), and the count of
/// simulations a diagnosis took, which two threads asking for the same simulation at once can
/// move by one ("(394 simulations" reads "(# simulations").
fn timeless(line: &str) -> String {
    let uncounted = uncounted(line);
    let line = uncounted.as_str();
    let mut out = String::new();
    let mut rest = line;
    while let Some(i) = rest.find(" in ") {
        out.push_str(&rest[..i + 4]);
        rest = &rest[i + 4..];
        let n = rest.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(rest.len());
        if n > 0 && rest[n..].starts_with(" s") {
            out.push('#');
            rest = &rest[n..];
        }
    }
    out.push_str(rest);
    out
}

fn uncounted(line: &str) -> String {
    match line.find(" simulations of the set") {
        Some(end) => {
            let start = line[..end].rfind('(').map_or(end, |i| i + 1);
            if line[start..end].chars().all(|c| c.is_ascii_digit() || c == '.') && start < end {
                format!("{}#{}", &line[..start], &line[end..])
            } else {
                line.to_string()
            }
        }
        None => line.to_string(),
    }
}

/// Whether the program's output shows the documented lines in order, from wherever the first
/// stands (the docs show an excerpt): a documented line `…` stands for any lines left out, and
/// one ending in ` …` for the rest of its line.
fn shows(documented: &[String], printed: &str) -> Result<(), String> {
    let printed: Vec<String> = printed.lines().map(timeless).collect();
    let mut at = 0;
    let mut skipping = true;
    for want in documented.iter().map(|l| timeless(l)) {
        if want.trim() == "…" {
            skipping = true;
            continue;
        }
        let matches = |got: &String| match want.strip_suffix(" …") {
            Some(head) => got.starts_with(head),
            None => *got == want,
        };
        match printed[at..].iter().position(matches) {
            Some(k) if k == 0 || skipping => at += k + 1,
            _ => {
                return Err(format!(
                    "the program does not print\n  {want}\nwhere the docs show it; it printed:\n{}",
                    printed.join("\n")
                ))
            }
        }
        skipping = false;
    }
    Ok(())
}

fn documents() -> Vec<PathBuf> {
    let mut files = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    files
}

#[test]
fn every_command_the_docs_show_with_its_output_prints_that_output() {
    let scratch = tempfile::tempdir().unwrap();
    let mut checked = 0;
    let mut cache: BTreeMap<Vec<Vec<String>>, String> = BTreeMap::new();
    let mut wrong = Vec::new();
    for file in documents() {
        let text = std::fs::read_to_string(&file).unwrap();
        let found = blocks(&text);
        for pair in found.windows(2) {
            let (command, output) = (&pair[0], &pair[1]);
            if command.lang != "sh" || !output.lang.is_empty() {
                continue;
            }
            let cmds: Vec<Vec<String>> = commands(command)
                .into_iter()
                .filter(|w| {
                    w.first().map(String::as_str) != Some("cargo") || w.get(1).map(String::as_str) != Some("test")
                })
                .collect();
            let dir = scratch.path().join(checked.to_string());
            std::fs::create_dir_all(&dir).unwrap();
            let printed = cache.entry(cmds.clone()).or_insert_with(|| run_block(&cmds, &dir));
            if let Err(e) = shows(&output.lines, printed) {
                wrong.push(format!("{}:{}: {e}", file.display(), output.line));
            }
            checked += 1;
        }
    }
    assert!(checked >= 4, "only {checked} commands with their output found in the docs");
    assert!(wrong.is_empty(), "{}", wrong.join("\n\n"));
}

#[test]
fn the_matcher_keeps_order_and_elides_only_where_the_docs_say() {
    let printed = "a\nb 1\nc in 3.2 s (x)\nd\n";
    assert_eq!(
        timeless("diagnosed 3 runs in 6.9 s (394 simulations of the set); …"),
        "diagnosed 3 runs in # s (# simulations of the set); …"
    );
    let doc = |l: &[&str]| l.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert!(shows(&doc(&["a", "b …", "c in 9 s (x)"]), printed).is_ok());
    assert!(shows(&doc(&["a", "…", "d"]), printed).is_ok());
    assert!(shows(&doc(&["b 1", "c …"]), printed).is_ok(), "an excerpt");
    assert!(shows(&doc(&["a", "d"]), printed).is_err(), "lines left out without a `…`");
    assert!(shows(&doc(&["b 1", "a"]), printed).is_err(), "out of order");
    assert!(shows(&doc(&["a", "b 2"]), printed).is_err());
    assert_eq!(
        words("run p.yaml --set 'theta0={steps: [[0.5, 10]]}'"),
        ["run", "p.yaml", "--set", "theta0={steps: [[0.5, 10]]}"]
    );
}

/// The sweep table of docs/figures.md ("Sweeping a33"), cell by cell, against the sweep run now.
#[test]
fn the_sweep_table_of_figures_md_is_what_the_sweep_measures() {
    let out = tempfile::tempdir().unwrap();
    let status = Command::new(env!("CARGO_BIN_EXE_patchboard"))
        .args(["sweep", "patches/fig4-baseline.yaml", "--mod", "patches/mods/fig10-viscous-damping.yaml"])
        .args(["--vary", "a33=0:0.12:7", "--pen", "theta", "--pen", "theta_dot", "--pen", "p_l", "--out"])
        .arg(out.path())
        .current_dir(root())
        .output()
        .unwrap();
    assert!(status.status.success(), "{}", String::from_utf8_lossy(&status.stderr));
    let summary = std::fs::read_to_string(out.path().join("summary.csv")).unwrap();
    let cell = |member: &str, pen: &str, column: &str| -> f64 {
        let mut lines = summary.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let c = header.iter().position(|h| *h == column).unwrap();
        let row = lines.map(|l| l.split(',').collect::<Vec<_>>()).find(|r| r[0] == member && r[2] == pen).unwrap();
        row[c].parse().unwrap()
    };
    let text = std::fs::read_to_string(root().join("docs/figures.md")).unwrap();
    let rows: Vec<Vec<String>> = text
        .lines()
        .skip_while(|l| !l.starts_with("| a33 | θ\u{307} peak"))
        .skip(2)
        .take_while(|l| l.starts_with('|'))
        .map(|l| l.trim_matches('|').split('|').map(|c| c.trim().to_string()).collect())
        .collect();
    assert_eq!(rows.len(), 7, "the table has a row per member");
    for r in rows {
        let member = format!("a33_{}", r[0]);
        let csv = std::fs::read_to_string(out.path().join(format!("{member}.csv"))).unwrap();
        let mut lines = csv.lines();
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let rate = header.iter().position(|h| *h == "theta_dot").unwrap();
        let samples: Vec<(f64, f64)> = lines
            .map(|l| l.split(',').collect::<Vec<_>>())
            .map(|f| (f[0].parse().unwrap(), f[rate].parse().unwrap()))
            .collect();
        let hold = samples.iter().filter(|(t, _)| *t >= 15.0).map(|s| s.1);
        let ripple = hold.clone().fold(f64::NEG_INFINITY, f64::max) - hold.fold(f64::INFINITY, f64::min);
        let measured = [
            format!("{:.3} ({:.2})", cell(&member, "theta_dot", "peak"), cell(&member, "theta_dot", "peak_at")),
            format!("{:.2}", cell(&member, "theta_dot", "settling_time")),
            format!("{:.3}°", cell(&member, "theta", "final")),
            format!("{:.2}", cell(&member, "theta", "settling_time")),
            format!("{:.1}", cell(&member, "p_l", "peak")),
            if cell(&member, "theta", "overloaded_amplifiers") == 0.0 { "none".into() } else { "some".into() },
            format!("{ripple:.3} °/s"),
            format!("{:.3} °/s", samples.last().unwrap().1),
        ];
        assert_eq!(r[1..], measured, "docs/figures.md's row for a33 = {}", r[0]);
    }
}

#[test]
fn every_command_of_the_readme_runs_as_written() {
    // Each `patchboard` command of the README's blocks, outputs moved to a scratch directory and
    // an optional `[--flag]` taken; `bash` scripts are left to CI's own run of them (they build
    // the release binary).
    let text = std::fs::read_to_string(root().join("README.md")).unwrap();
    let scratch = tempfile::tempdir().unwrap();
    let mut ran = 0;
    for block in blocks(&text).iter().filter(|b| b.lang == "sh") {
        let cmds: Vec<Vec<String>> = commands(block)
            .into_iter()
            .filter(|w| {
                w.first().map(String::as_str) == Some("patchboard") || w.get(1).map(String::as_str) == Some("run")
            })
            .map(|w| w.into_iter().map(|a| a.trim_matches(|c| c == '[' || c == ']').to_string()).collect())
            .collect();
        if !cmds.is_empty() {
            let dir = scratch.path().join(block.line.to_string());
            std::fs::create_dir_all(&dir).unwrap();
            run_block(&cmds, &dir);
            ran += cmds.len();
        }
    }
    assert!(ran >= 20, "only {ran} README commands found");
}
