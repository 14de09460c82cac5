//! A run's recording as a recorder chart.

use crate::args::Layout;
use patchboard_engine::Recording;
use patchboard_plot::{Chart, Lane, Trace};

pub fn recording_chart(rec: &Recording, title: &str, layout: Layout) -> Chart {
    let lanes = match layout {
        Layout::Overlay => {
            let traces = (0..rec.pens.len())
                .map(|i| {
                    let p = &rec.pens[i];
                    let label = format!("{} / {} {}", p.label, fmt_scale(p.full_scale.abs()), p.unit);
                    Trace::new(label, rec.t.clone(), rec.normalised(i))
                })
                .collect();
            vec![Lane::new("all pens normalised to full scale (±1)", traces).range(-1.0, 1.0).marks(vec![0.0])]
        }
        Layout::Strips => (0..rec.pens.len())
            .map(|i| {
                let p = &rec.pens[i];
                let fs = p.full_scale.abs();
                let title = format!("{}  [{}]   full scale ±{}", p.label, p.unit, fmt_scale(fs));
                Lane::new(title, vec![Trace::new(p.label.clone(), rec.t.clone(), rec.physical(i)).ink(i)])
                    .range(-fs, fs)
                    .marks(vec![0.0])
            })
            .collect(),
    };
    Chart { title: title.to_string(), lanes }
}

fn fmt_scale(v: f64) -> String {
    if v.abs() >= 1e5 {
        format!("{v:.3e}")
    } else {
        format!("{}", (v * 1e4).round() / 1e4)
    }
}
