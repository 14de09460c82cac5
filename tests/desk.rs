//! The analog programmer's desk: charts as PNG or SVG, lanes that fit their pens, X–Y plots,
//! and the patch board drawn as a schematic.

use crate::support::{load, patches, root};
use patchboard_engine::board::Board;
use patchboard_patch::Patch;
use patchboard_plot::{
    clip, Bars, Chart, Edge, Format, Lane, Node, PlotError, Schematic, Symbol, Trace, XyChart, XyPlot, XyTrace,
};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

mod outputs;
mod scaling_report;
mod sweep;

/// The board as the plot crate's schematic, as `patchboard draw` hands it over.
fn schematic(patch: &Patch, base: Option<&Patch>, title: &str) -> Schematic {
    let board = Board::of(patch, base);
    Schematic {
        title: title.into(),
        caption: board.caption,
        nodes: board
            .parts
            .into_iter()
            .map(|p| {
                let n = Node {
                    inside: p.look.inside,
                    lines: p.look.lines,
                    ..Node::new(p.id, Symbol::named(p.look.symbol))
                };
                n.highlighted(p.highlighted)
            })
            .collect(),
        edges: board
            .wires
            .into_iter()
            .map(|w| Edge { label: w.label, ..Edge::new(w.from, w.to) }.highlighted(w.highlighted))
            .collect(),
    }
}

fn patchboard(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_patchboard")).args(args).current_dir(root()).output().expect("the binary runs")
}

fn ok(out: &Output) -> String {
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(out.status.success(), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    stdout
}

/// Parses an SVG as XML and returns its text elements' contents.
fn svg_texts(bytes: &[u8]) -> Vec<String> {
    let text = std::str::from_utf8(bytes).expect("an SVG is UTF-8");
    let doc = roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("the SVG does not parse: {e}"));
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants().filter(|n| n.has_tag_name("text")).map(|n| n.text().unwrap_or("").trim().to_string()).collect()
}

fn fig4() -> PathBuf {
    patches().join("fig4-baseline.yaml")
}

fn fig4_with(m: &str) -> (patchboard_patch::Patch, patchboard_patch::Patch) {
    let base = load(&fig4(), &[], &[]);
    let modded = load(&fig4(), &[patches().join("mods").join(m)], &[]);
    (modded, base)
}

/// Every input the machine reads is a wire on the schematic: each component's edges (but a
/// summer's feedback pot, which divides and is drawn as `fb`) are its block's inputs, for a
/// patch with every kind of named port and Figure 4.
#[test]
fn every_input_port_of_every_kind_is_drawn_as_a_wire() {
    let components = [
        "u: {kind: command, input: u}",
        "c: {kind: comparator, inputs: [u]}",
        "ff: {kind: flip_flop, set: c, reset: c*-1}",
        "x: {kind: integrator, inputs: [u], ic_input: u, ic_control: ff, hold: c}",
        "sw: {kind: switch, control: c, positive: x, negative: u}",
        "dz: {kind: dead_zone, input: x, upper: u, lower: u}",
        "th: {kind: track_hold, input: x, control: c}",
        "ss: {kind: s_surface, error: x, rate: u, k_e: 1, k_v: 1}",
        "m: {kind: multiplier, inputs: [sw, dz]}",
        "s: {kind: summer, inputs: [m, th, ss]}",
    ];
    let text = format!(
        "inputs: {{u: {{default: {{steps: [[0.5, 1]]}}}}}}\ncomponents:\n{}pens: [{{id: s, signal: s}}]\n",
        components.iter().map(|c| format!("  {c}\n")).collect::<String>()
    );
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ports.yaml");
    std::fs::write(&path, text).unwrap();
    for patch in [load(&path, &[], &[]), load(&fig4(), &[], &[])] {
        let machine = patchboard_engine::Machine::build(&patch, &patchboard_engine::BuildOptions::default()).unwrap();
        let mut want: Vec<(String, String)> =
            machine.wires().into_iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
        let schematic = schematic(&patch, None, "ports");
        let mut drawn: Vec<(String, String)> = schematic
            .edges
            .iter()
            .filter(|e| e.label.as_deref() != Some("fb"))
            .map(|e| (e.from.clone(), e.to.clone()))
            .collect();
        want.sort();
        drawn.sort();
        assert_eq!(drawn, want, "{}", patch.name);
    }
}

#[test]
fn every_component_of_figure_4_is_drawn_once_and_no_two_overlap() {
    let patch = load(&fig4(), &[], &[]);
    assert_eq!(patch.components.len(), 86);
    let schematic = schematic(&patch, None, "Figure 4");
    let mut ids: Vec<&str> = schematic.nodes.iter().map(|n| n.id.as_str()).collect();
    let mut want: Vec<&str> = patch.components.iter().map(|c| c.id.as_str()).collect();
    ids.sort_unstable();
    want.sort_unstable();
    assert_eq!(ids, want);
    let layout = schematic.layout().unwrap();
    assert_eq!(layout.nodes.len(), 86);
    for (i, a) in layout.nodes.iter().enumerate() {
        for b in &layout.nodes[i + 1..] {
            let apart = a.x + a.w <= b.x || b.x + b.w <= a.x || a.y + a.h <= b.y || b.y + b.h <= a.y;
            assert!(apart, "{} at {:?} overlaps {} at {:?}", a.id, (a.x, a.y, a.w, a.h), b.id, (b.x, b.y, b.w, b.h));
        }
    }
    // Every wire starts at its source's output and ends at its target's symbol, inside the page.
    for w in &layout.wires {
        let at = |id: &str| layout.nodes.iter().find(|n| n.id == id).unwrap();
        let (src, dst) = (at(&w.from), at(&w.to));
        let (first, last) = (w.points[0], *w.points.last().unwrap());
        assert_eq!(first.0, src.symbol.0 + src.symbol.2, "{} → {}", w.from, w.to);
        assert_eq!(last.0, dst.symbol.0, "{} → {}", w.from, w.to);
        assert!((dst.symbol.1..=dst.symbol.1 + dst.symbol.3).contains(&last.1), "{} → {}", w.from, w.to);
        assert!(w
            .points
            .iter()
            .all(|p| p.0 >= 0 && p.1 >= 0 && p.0 <= layout.width as i32 && p.1 <= layout.height as i32));
    }

    let texts = svg_texts(&schematic.render(Format::Svg).unwrap());
    for id in &want {
        assert_eq!(texts.iter().filter(|t| t == id).count(), 1, "`{id}` written once in the SVG");
    }
}

#[test]
fn the_figure_10_and_16_mods_are_highlighted_on_figure_4() {
    let highlighted = |m: &str| {
        let (patch, base) = fig4_with(m);
        let s = schematic(&patch, Some(&base), "");
        let mut on: Vec<String> = s.nodes.iter().filter(|n| n.highlighted).map(|n| n.id.clone()).collect();
        on.sort();
        let mut wires: Vec<(String, String)> =
            s.edges.iter().filter(|e| e.highlighted).map(|e| (e.from.clone(), e.to.clone())).collect();
        wires.sort();
        (on, wires)
    };
    // Figure 10 adds pots 33 and its scaling, and connects them into T_d (sum_td changes).
    let (on, wires) = highlighted("fig10-viscous-damping.yaml");
    assert_eq!(on, ["pot33", "scale33", "sum_td"]);
    let pairs = [("inv25", "pot33"), ("pot33", "scale33"), ("scale33", "sum_td")];
    assert_eq!(wires, pairs.map(|(a, b)| (a.to_string(), b.to_string())));
    let (on, wires) = highlighted("fig16-still-water-drag.yaml");
    assert_eq!(on, ["pot34", "scale34", "sq_w", "sum_td"]);
    assert_eq!(wires.len(), 4, "{wires:?}");
}

#[test]
fn draw_writes_svg_or_png_by_extension_and_refuses_others() {
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("fig10.svg");
    let fig4 = "patches/fig4-baseline.yaml";
    let mod10 = "patches/mods/fig10-viscous-damping.yaml";
    let stdout = ok(&patchboard(&["draw", fig4, "--mod", mod10, "--out", svg.to_str().unwrap()]));
    assert!(stdout.contains("88 components"), "{stdout}");
    let texts = svg_texts(&std::fs::read(&svg).unwrap());
    assert!(texts.iter().any(|t| t.contains("highlighted: what fig10-viscous-damping adds or changes")));
    let png = dir.path().join("fig4.png");
    ok(&patchboard(&["draw", fig4, "--out", png.to_str().unwrap()]));
    assert_eq!(&std::fs::read(&png).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let out = patchboard(&["draw", fig4, "--out", dir.path().join("fig4.pdf").to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2, "nothing else written");
}

#[test]
fn plot_writes_svg_or_png_by_extension_and_a_gif_is_exit_2_with_no_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let osc = "examples/oscillator.yaml";
    ok(&patchboard(&["run", osc, "--t-end", "2", "--plot", &path("osc.svg")]));
    let texts = svg_texts(&std::fs::read(path("osc.svg")).unwrap());
    // A pen of full scale 1 in plain units reads as its label alone.
    assert!(texts.iter().any(|t| t == "x") && !texts.iter().any(|t| t.starts_with("x /")), "{texts:?}");
    ok(&patchboard(&["run", osc, "--t-end", "2", "--plot", &path("osc.png")]));
    assert_eq!(&std::fs::read(path("osc.png")).unwrap()[..8], b"\x89PNG\r\n\x1a\n");
    let out = patchboard(&["run", osc, "--t-end", "2", "--plot", &path("osc.gif")]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("osc.gif") && stderr.contains("`.png` or `.svg`"), "{stderr}");
    assert!(String::from_utf8_lossy(&out.stdout).is_empty(), "checked before the run");
    let mut left: Vec<String> =
        std::fs::read_dir(dir.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    left.sort();
    assert_eq!(left, ["osc.png", "osc.svg"]);
}

#[test]
fn every_chart_the_project_writes_as_svg_parses() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    let fig4 = "patches/fig4-baseline.yaml";
    ok(&patchboard(&["run", fig4, "--t-end", "2", "--plot", &path("overlay.svg")]));
    let texts = svg_texts(&std::fs::read(path("overlay.svg")).unwrap());
    assert!(texts.iter().any(|t| t == "θ / 35 deg"), "{texts:?}");
    ok(&patchboard(&["run", fig4, "--t-end", "2", "--layout", "strips", "--plot", &path("strips.svg")]));
    svg_texts(&std::fs::read(path("strips.svg")).unwrap());
    ok(&patchboard(&["run", fig4, "--t-end", "2", "--xy", "theta:theta_dot", "--plot", &path("xy.svg")]));
    let texts = svg_texts(&std::fs::read(path("xy.svg")).unwrap());
    assert!(texts.iter().any(|t| t == "θ [deg]"), "{texts:?}");
    let ck = "examples/course-keeping";
    let (ideal, gear) = (format!("{ck}/ideal.yaml"), format!("{ck}/gear.yaml"));
    ok(&patchboard(&["compare", &ideal, &gear, "--t-end", "5", "--pen", "psi", "--plot", &path("compare.svg")]));
    let texts = svg_texts(&std::fs::read(path("compare.svg")).unwrap());
    assert!(texts.iter().any(|t| t.starts_with("Course keeping: (a)")), "a title from the patches: {texts:?}");
    let bars = Bars { title: "ranking".into(), x_label: "ΔBIC".into(), bars: vec![("a & b <c>".into(), 3.0)] };
    let texts = svg_texts(&bars.render(Format::Svg, 600, 200).unwrap());
    assert!(texts.iter().any(|t| t == "ranking"));
    let xy = XyChart { title: "circle".into(), plots: vec![circle()] };
    svg_texts(&xy.render(Format::Svg, 500, 500).unwrap());
}

fn circle() -> XyPlot {
    let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
    let trace = XyTrace::new("y against x", t.iter().map(|t| t.cos()).collect(), t.iter().map(|t| -t.sin()).collect());
    XyPlot::new("x", "y", vec![trace]).ranges((-1.0, 1.0), (-1.0, 1.0))
}

#[test]
fn xy_with_an_unknown_pen_exits_2_naming_the_pens() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("vdp.png");
    let out = patchboard(&["run", "examples/oscillator.yaml", "--plot", png.to_str().unwrap(), "--xy", "x:v"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("no pen `v`; its pens are x, y"), "{stderr}");
    assert!(!png.exists());
    let out = patchboard(&["run", "examples/oscillator.yaml", "--plot", png.to_str().unwrap(), "--xy", "x:y"]);
    ok(&out);
    assert_eq!(&std::fs::read(&png).unwrap()[..4], b"\x89PNG");
}

fn lane(y: Vec<f64>) -> Lane {
    let t = (0..y.len()).map(|i| i as f64).collect();
    Lane::new("pen", vec![Trace::new("pen", t, y)])
}

#[test]
fn a_one_signed_pen_gets_a_lane_from_0_and_others_keep_their_range() {
    // A 0/1 signal on a lane declared ±1.
    assert_eq!(lane(vec![0.0, 1.0, 1.0, 0.0]).range(-1.0, 1.0).scale(), (0.0, 1.0));
    // A magnitude that stays within full scale, and one that goes beyond it.
    assert_eq!(lane(vec![0.2, 3.0, 1.5]).range(-35.0, 35.0).scale(), (0.0, 35.0));
    assert_eq!(lane(vec![0.2, 40.0]).range(-35.0, 35.0).scale(), (0.0, 40.0));
    // Never above 0: [bottom, 0].
    assert_eq!(lane(vec![-0.5, -0.1]).range(-1.0, 1.0).scale(), (-1.0, 0.0));
    // Both signs: the declared range, widened to the data.
    assert_eq!(lane(vec![-0.5, 0.5]).range(-1.0, 1.0).scale(), (-1.0, 1.0));
    assert_eq!(lane(vec![-1.5, 0.5]).range(-1.0, 1.0).scale(), (-1.5, 1.0));
    // No range: the data's own.
    assert_eq!(lane(vec![2.0, 3.0]).scale(), (2.0, 3.0));
}

#[test]
fn a_trace_is_cut_to_its_lane_at_the_crossings() {
    // Up through the top of the lane, back in, and a sample that is not finite.
    let points = [(0.0, 0.0), (1.0, 2.0), (2.0, 0.0), (3.0, 0.5), (4.0, f64::NAN), (5.0, 0.5), (6.0, 0.0)];
    let pieces = clip(&points, (0.0, 10.0), (-1.0, 1.0));
    assert_eq!(pieces.len(), 3, "{pieces:?}");
    for p in pieces.iter().flatten() {
        assert!(p.1 >= -1.0 && p.1 <= 1.0 && p.0 >= 0.0 && p.0 <= 10.0, "{p:?} outside the lane");
    }
    assert_eq!(pieces[0], [(0.0, 0.0), (0.5, 1.0)]);
    assert_eq!(pieces[1], [(1.5, 1.0), (2.0, 0.0), (3.0, 0.5)]);
    assert_eq!(pieces[2], [(5.0, 0.5), (6.0, 0.0)]);
    // A segment that only passes through the lane keeps its inside part.
    assert_eq!(clip(&[(0.0, -3.0), (4.0, 5.0)], (0.0, 10.0), (-1.0, 1.0)), [vec![(1.0, -1.0), (2.0, 1.0)]]);
    assert!(clip(&[(0.0, 3.0), (1.0, 4.0)], (0.0, 10.0), (-1.0, 1.0)).is_empty());
}

#[test]
fn an_absurd_size_is_an_error_not_an_allocation() {
    let chart = Chart { title: "big".into(), lanes: vec![lane(vec![0.0, 1.0])] };
    for (w, h) in [(20_000, 400), (12_000, 12_000), (0, 400)] {
        match chart.render(Format::Png, w, h) {
            Err(PlotError::TooLarge { width, height }) => assert_eq!((width, height), (w, h)),
            other => panic!("{w} × {h}: {other:?}"),
        }
    }
    let message = chart.render(Format::Svg, 20_000, 400).unwrap_err().to_string();
    assert!(message.contains("20000 × 400 px") && message.contains("smaller size"), "{message}");
    assert!(chart.render(Format::Png, 1000, 400).is_ok());
}

#[test]
fn format_comes_from_the_extension() {
    assert_eq!(Format::from_path(Path::new("a/b.SVG")).unwrap(), Format::Svg);
    assert_eq!(Format::from_path(Path::new("fig.png")).unwrap(), Format::Png);
    for bad in ["fig.gif", "fig", "fig.svg.bak"] {
        let e = Format::from_path(Path::new(bad)).unwrap_err().to_string();
        assert!(e.contains(bad) && e.contains("`.png` or `.svg`"), "{e}");
    }
}

/// CSV numbers as a user reads them: each the shortest text that reads back to the same f64
/// (an exponent where it is shorter), and times exact multiples of the sample interval, with
/// no float noise (`0.35`, never `0.35000000000000003`).
#[test]
fn csv_numbers_are_shortest_and_times_exact() {
    let yaml = "components:\n  one: {kind: constant, value: -0.5}\n  x: {kind: integrator, inputs: [one]}\n  k: {kind: pot, input: y, setting: 0.9}\n  y: {kind: integrator, inputs: [k*10], ic: -1}\npens:\n  - {id: x, signal: x}\n  - {id: y, signal: y}\n";
    let run = crate::support::machine(yaml)
        .run(&patchboard_engine::RunConfig { t_end: 12.0, dt: 0.01, sample: 0.05, ..Default::default() })
        .unwrap();
    let mut bytes = Vec::new();
    run.recording.write_csv(&mut bytes).unwrap();
    let text = String::from_utf8(bytes).unwrap();
    let mut rows = text.lines();
    assert_eq!(rows.next(), Some("t,x,y"));
    let mut saw_exponent = false;
    for (k, row) in rows.enumerate() {
        let cells: Vec<&str> = row.split(',').collect();
        // The time is k × 0.05 written as a decimal would be.
        let want = format!("{}", (k as f64 * 5.0).round() / 100.0);
        assert_eq!(cells[0], want, "row {k}: {row}");
        for c in &cells[1..] {
            let v: f64 = c.parse().unwrap();
            // Shortest: Rust's `{}` of the same number, or its `{:e}` when that is shorter.
            let (plain, exp) = (format!("{v}"), format!("{v:e}"));
            let shortest = if exp.len() < plain.len() { exp } else { plain };
            assert_eq!(*c, shortest, "row {k}: {row}");
            saw_exponent |= c.contains('e');
        }
    }
    // y decays as e^(−9t): by 12 s its samples are far below 1e-5, written with an exponent.
    assert!(saw_exponent, "{text}");
}
