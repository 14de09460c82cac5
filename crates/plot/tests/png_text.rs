//! The text on PNGs, read back from the pixels: every bar of a ranking carries its label, and
//! combining marks (θ̇, ẋ, ψ̇, |θ̇|) are inked over their letters in every kind of figure.
//!
//! Set `PATCHBOARD_PLOT_DUMP` to a directory to keep the PNGs drawn here, to look at them.

use patchboard_plot::{Bars, Chart, Edge, Format, Lane, Node, Schematic, Symbol, Trace, XyChart, XyPlot, XyTrace};

struct Image {
    w: usize,
    h: usize,
    rgb: Vec<u8>,
}

impl Image {
    fn decode(png_bytes: &[u8]) -> Image {
        let decoder = png::Decoder::new(png_bytes);
        let mut reader = decoder.read_info().unwrap();
        let mut rgb = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut rgb).unwrap();
        assert_eq!(info.color_type, png::ColorType::Rgb);
        rgb.truncate(info.buffer_size());
        Image { w: info.width as usize, h: info.height as usize, rgb }
    }
    fn px(&self, x: usize, y: usize) -> [u8; 3] {
        let i = (y * self.w + x) * 3;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
    /// How much ink is on a pixel: 0 on white, 765 on black.
    fn ink(&self, x: usize, y: usize) -> i32 {
        765 - self.px(x, y).iter().map(|&c| c as i32).sum::<i32>()
    }
    /// Text-dark (the paper and the grid are far lighter).
    fn dark(&self, x: usize, y: usize) -> bool {
        self.ink(x, y) > 300
    }
}

fn dump(name: &str, png_bytes: &[u8]) {
    if let Some(dir) = std::env::var_os("PATCHBOARD_PLOT_DUMP") {
        let dir = std::path::PathBuf::from(dir);
        std::fs::create_dir_all(&dir).unwrap();
        let file: String = name
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c.to_string() } else { format!("_{:x}", c as u32) })
            .collect();
        std::fs::write(dir.join(format!("{file}.png")), png_bytes).unwrap();
    }
}

// ---------------------------------------------------------------------------------------------
// The ranking's labels.

const RED: [u8; 3] = [200, 30, 30];
const BLUE: [u8; 3] = [20, 70, 180];

/// The bars' rows (top, bottom) from their inks, top to bottom.
fn bar_rows(img: &Image) -> Vec<(usize, usize)> {
    let mut rows: Vec<(usize, usize)> = Vec::new();
    for y in 0..img.h {
        let filled = (0..img.w).filter(|&x| matches!(img.px(x, y), RED | BLUE)).count();
        if filled >= 20 {
            match rows.last_mut() {
                Some(r) if r.1 + 1 == y => r.1 = y,
                _ => rows.push((y, y)),
            }
        }
    }
    rows
}

/// The y axis: the leftmost column dark all the way down the bars.
fn axis_column(img: &Image, rows: &[(usize, usize)]) -> usize {
    let (top, bottom) = (rows[0].0, rows[rows.len() - 1].1);
    (0..img.w).find(|&x| (top..=bottom).all(|y| img.dark(x, y))).expect("no y axis")
}

/// For each bar, the dark pixels in the left margin level with the bar (short of the axis and
/// its ticks), and the leftmost and rightmost dark columns there.
fn label_ink(png_bytes: &[u8], n: usize) -> Vec<(usize, Option<(usize, usize)>)> {
    let img = Image::decode(png_bytes);
    let rows = bar_rows(&img);
    assert_eq!(rows.len(), n, "cannot find the {n} bars: {rows:?}");
    let axis = axis_column(&img, &rows);
    assert!(axis > 100, "the label margin is gone: axis at {axis}");
    rows.iter()
        .map(|&(top, bottom)| {
            let mut count = 0;
            let mut span: Option<(usize, usize)> = None;
            for y in top..=bottom {
                for x in 0..axis - 6 {
                    if img.dark(x, y) {
                        count += 1;
                        span = Some(span.map_or((x, x), |(a, b)| (a.min(x), b.max(x))));
                    }
                }
            }
            (count, span)
        })
        .collect()
}

fn ranking(labels: &[&str]) -> Bars {
    let values = [30.0, 12.0, -3.0, 5.0, 1.0, 0.5];
    Bars {
        title: "BIC improvement over the patch as it is (each hypothesis alone)".into(),
        x_label: "BIC(patch) − BIC(patch + hypothesis)".into(),
        bars: labels.iter().zip(values).map(|(l, v)| (l.to_string(), v)).collect(),
    }
}

fn render_ranking(bars: &Bars) -> Vec<u8> {
    // The size the diagnosis draws its ranking.png at.
    bars.render(Format::Png, 1100, 60 + 42 * bars.bars.len() as u32).unwrap()
}

#[test]
fn every_bar_of_a_ranking_has_its_label_inked_beside_it() {
    let long = "pot_7_drift_and_a_much_longer_hypothesis_name_than_the_margin_holds";
    let labels = ["leak_c1", "pot_7_drift", long, "gain θ\u{307} ×2"];
    let bars = ranking(&labels);
    let png_bytes = render_ranking(&bars);
    dump("ranking", &png_bytes);
    let ink = label_ink(&png_bytes, labels.len());
    for (label, (count, _)) in labels.iter().zip(&ink) {
        assert!(*count >= 20, "the label {label:?} is not drawn beside its bar: {count} dark pixels");
    }
    // Right-aligned against the axis: the short label starts right of the long one, and they
    // end together; the long one is kept inside the chart.
    let spans: Vec<(usize, usize)> = ink.iter().map(|(_, s)| s.unwrap()).collect();
    assert!(spans[0].0 > spans[1].0 && spans[1].0 > spans[2].0, "{spans:?}");
    assert!(spans.iter().all(|s| s.1.abs_diff(spans[0].1) <= 2), "{spans:?}");
    assert!(spans[2].0 >= 8, "the long label runs off the chart: {spans:?}");
    // The SVG writes the same labels (the long one cut short).
    let svg = String::from_utf8(bars.render(Format::Svg, 1100, 230).unwrap()).unwrap();
    for label in ["leak_c1", "pot_7_drift", "pot_7_drift_and", "gain θ\u{307} ×2"] {
        assert!(svg.contains(&format!(">\n{label}")), "{label:?} is not in the SVG");
    }
    assert!(!svg.contains(long) && svg.contains('…'));
    // Escaped, so the SVG stays XML.
    let svg = String::from_utf8(ranking(&["a & b <c>"]).render(Format::Svg, 600, 200).unwrap()).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    assert!(doc.descendants().any(|n| n.has_tag_name("text") && n.text().map(str::trim) == Some("a & b <c>")));
}

#[test]
fn a_ranking_with_empty_labels_has_a_blank_label_margin() {
    let png_bytes = render_ranking(&ranking(&["", "", "", ""]));
    dump("ranking-unlabelled", &png_bytes);
    let ink = label_ink(&png_bytes, 4);
    assert!(ink.iter().all(|(count, _)| *count == 0), "{ink:?}");
}

#[test]
fn a_crowded_ranking_still_labels_every_bar() {
    let labels: Vec<String> = (0..30).map(|i| format!("hypothesis_{i}")).collect();
    let bars = Bars {
        title: "many".into(),
        x_label: "ΔBIC".into(),
        bars: labels.iter().enumerate().map(|(i, l)| (l.clone(), 30.0 - i as f64)).collect(),
    };
    let png_bytes = bars.render(Format::Png, 1100, 60 + 14 * 30).unwrap();
    dump("ranking-crowded", &png_bytes);
    let ink = label_ink(&png_bytes, 30);
    assert!(ink.iter().all(|(count, _)| *count >= 10), "{ink:?}");
}

// ---------------------------------------------------------------------------------------------
// Combining marks.

/// The box (x0, y0, x1, y1) of the pixels `with` inks that `without` does not.
fn added_ink(with: &Image, without: &Image) -> Option<(usize, usize, usize, usize)> {
    assert_eq!((with.w, with.h), (without.w, without.h));
    let mut b: Option<(usize, usize, usize, usize)> = None;
    for y in 0..with.h {
        for x in 0..with.w {
            if with.ink(x, y) - without.ink(x, y) > 60 {
                b = Some(b.map_or((x, y, x, y), |(x0, y0, x1, y1)| (x0.min(x), y0.min(y), x1.max(x), y1.max(y))));
            }
        }
    }
    b
}

/// Draws `label` and `label` without its combining marks the same way; what the marks add must
/// be a mark: small, dark, clear of the base letter's ink and just over it.
fn assert_mark_over_base(kind: &str, label: &str, draw: &dyn Fn(&str) -> Vec<u8>) {
    let bare: String = label.chars().filter(|c| !('\u{300}'..='\u{36f}').contains(c)).collect();
    let (with_png, without_png) = (draw(label), draw(&bare));
    dump(&format!("{kind} {label}"), &with_png);
    let (with, without) = (Image::decode(&with_png), Image::decode(&without_png));
    let Some((x0, y0, x1, y1)) = added_ink(&with, &without) else {
        panic!("{kind}: the mark of {label:?} is not inked (the PNG is the same as for {bare:?})");
    };
    assert!(x1 - x0 <= 8 && y1 - y0 <= 8, "{kind} {label:?}: the marks' ink is not one mark: {:?}", (x0, y0, x1, y1));
    assert!(
        (y0..=y1).any(|y| (x0..=x1).any(|x| with.dark(x, y))),
        "{kind} {label:?}: the mark is too faint to read at {:?}",
        (x0, y0, x1, y1)
    );
    let on_base = (y0..=y1).flat_map(|y| (x0..=x1).map(move |x| (x, y))).filter(|&(x, y)| without.dark(x, y)).count();
    assert_eq!(on_base, 0, "{kind} {label:?}: the mark is drawn on its letter's ink at {:?}", (x0, y0, x1, y1));
    // Just over the letter: its ink a few pixels down, under the mark or beside it (an x's
    // arms).
    let columns = x0.saturating_sub(3)..=(x1 + 3).min(with.w - 1);
    let under = (y1 + 1..(y1 + 6).min(with.h)).any(|y| columns.clone().any(|x| without.dark(x, y)));
    assert!(under, "{kind} {label:?}: no letter just under the mark at {:?}", (x0, y0, x1, y1));
}

const MARKED: [&str; 5] = ["θ\u{307}", "x\u{307}", "ψ\u{307}", "|θ\u{307}|", "θ\u{307} / 10 deg/s"];

fn time() -> (Vec<f64>, Vec<f64>) {
    let t: Vec<f64> = (0..200).map(|i| i as f64 * 0.05).collect();
    let y = t.iter().map(|t| (t * 0.7).sin()).collect();
    (t, y)
}

fn lanes_chart(title: &str, lane: &str, trace: &str) -> Vec<u8> {
    let (t, y) = time();
    let chart = Chart {
        title: title.into(),
        lanes: vec![
            Lane::new(
                lane,
                vec![Trace::new(trace, t.clone(), y.clone()), Trace::new("z", t.clone(), y.clone()).ink(2)],
            ),
            Lane::new("second lane", vec![Trace::new("p", t.clone(), y.clone())]),
        ],
    };
    chart.render(Format::Png, 900, 460).unwrap()
}

fn overlay_chart(trace: &str) -> Vec<u8> {
    let (t, y) = time();
    let chart = Chart {
        title: "overlay".into(),
        lanes: vec![Lane::new("pens", vec![Trace::new(trace, t.clone(), y.clone()), Trace::new("z", t, y).dashed()])],
    };
    chart.render(Format::Png, 900, 360).unwrap()
}

fn xy(title: &str, y_label: &str, trace: &str) -> Vec<u8> {
    let (t, y) = time();
    let chart = XyChart {
        title: title.into(),
        plots: vec![XyPlot::new(
            "x",
            y_label,
            vec![XyTrace::new(trace, t.clone(), y.clone()), XyTrace::new("model", y, t)],
        )],
    };
    chart.render(Format::Png, 520, 520).unwrap()
}

fn schematic(id: &str, line: &str) -> Vec<u8> {
    let s = Schematic {
        title: "patch".into(),
        caption: None,
        nodes: vec![
            Node::new("in", Symbol::Constant).inside("1"),
            Node::new(id, Symbol::Integrator).line(line),
            Node::new("out", Symbol::Summer),
        ],
        edges: vec![Edge::new("in", id), Edge::new(id, "out").label("0.5")],
    };
    s.render(Format::Png).unwrap()
}

#[test]
fn combining_marks_are_inked_over_their_letters_in_every_kind_of_figure() {
    for label in MARKED {
        assert_mark_over_base("chart title", label, &|l| lanes_chart(l, "lane", "y"));
        assert_mark_over_base("lane title", label, &|l| lanes_chart("chart", l, "y"));
        assert_mark_over_base("lanes legend", label, &|l| lanes_chart("chart", "lane", l));
        assert_mark_over_base("overlay legend", label, &|l| overlay_chart(l));
        assert_mark_over_base("xy title", label, &|l| xy(l, "y", "run"));
        assert_mark_over_base("xy y axis", label, &|l| xy("xy", l, "run"));
        assert_mark_over_base("xy legend", label, &|l| xy("xy", "y", l));
        assert_mark_over_base("bars label", label, &|l| render_ranking(&ranking(&["a", l, "b"])));
        assert_mark_over_base("bars title", label, &|l| {
            render_ranking(&Bars { title: l.into(), x_label: "ΔBIC".into(), bars: vec![("a".into(), 1.0)] })
        });
        assert_mark_over_base("schematic line", label, &|l| schematic("int", l));
    }
    // Node ids name wires too, so one without a space.
    for label in ["θ\u{307}", "x\u{307}", "ψ\u{307}", "|θ\u{307}|"] {
        assert_mark_over_base("schematic id", label, &|l| schematic(l, "ic 0"));
    }
}

#[test]
fn a_composed_mark_stands_where_the_precomposed_letter_has_it() {
    // ẋ exists precomposed (U+1E8B); x with U+0307 must look the same; ψ̇ has no precomposed form.
    let draw = |l: &str| Image::decode(&overlay_chart(l));
    let plain = draw("x");
    let composed = added_ink(&draw("x\u{307}"), &plain).expect("no dot on x\u{307}");
    let precomposed = added_ink(&draw("\u{1E8B}"), &plain).expect("no dot on \u{1E8B}");
    let centre = |b: (usize, usize, usize, usize)| ((b.0 + b.2) as f64 / 2.0, (b.1 + b.3) as f64 / 2.0);
    let (a, b) = (centre(composed), centre(precomposed));
    assert!((a.0 - b.0).abs() <= 1.0 && (a.1 - b.1).abs() <= 1.0, "x\u{307} {composed:?}, \u{1E8B} {precomposed:?}");
}

#[test]
fn marks_stack_and_go_under_letters_that_descend() {
    for label in ["θ\u{308}", "P\u{307}", "\u{1E56}\u{307}", "θ\u{307}\u{307}", "T\u{302}"] {
        assert_mark_over_base("legend", label, &|l| overlay_chart(l));
    }
    // A dot below ψ, under its tail: more ink, none of it on the ψ.
    let plain = Image::decode(&overlay_chart("ψ"));
    let with = Image::decode(&overlay_chart("ψ\u{323}"));
    let (x0, y0, x1, y1) = added_ink(&with, &plain).expect("no dot under ψ");
    assert!((y0..=y1).all(|y| (x0..=x1).all(|x| !plain.dark(x, y))), "the dot is on the ψ");
    assert!((y0.saturating_sub(5)..y0).any(|y| (x0..=x1).any(|x| plain.dark(x, y))), "the dot is not under the ψ");
}
