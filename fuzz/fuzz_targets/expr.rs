//! Any text as a pot expression: parsed, its names listed, evaluated.
#![no_main]

use libfuzzer_sys::fuzz_target;
use patchboard_patch::expr::Expr;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(e) = Expr::parse(text) {
        let n = e.names().len();
        let _ = e.eval(&|name| (name.len() % 3 != 0).then_some(n as f64 + 0.5));
    }
});
