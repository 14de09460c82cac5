//! How the reports write numbers.

/// A number in four significant figures: `0.4043`, `79629`, `1.25e-3`.
pub fn sig(v: f64) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    let a = v.abs();
    if a == 0.0 {
        "0".into()
    } else if a >= 1000.0 {
        format!("{v:.0}")
    } else if a < 1e-3 {
        format!("{v:.3e}")
    } else {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.decimals$}")
    }
}

/// A fraction as a percentage with two decimals: `1.25 %`.
pub fn pct(v: f64) -> String {
    format!("{:.2} %", 100.0 * v)
}

/// A parameter's unit after its value: nothing for a factor (unit "1").
pub fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() || unit == "1" {
        String::new()
    } else {
        format!(" {unit}")
    }
}
