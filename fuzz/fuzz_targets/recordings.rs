//! Any bytes as a recording set: the part before the first 0xFF byte is `recordings.yaml`,
//! the rest `a.csv` (0xFF is never UTF-8, so neither file can hold it). Both are written to a
//! directory of this process's own and loaded with `RecordingSet::load`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use patchboard_diagnose::RecordingSet;
use std::path::PathBuf;
use std::sync::OnceLock;

fn dir() -> &'static PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let d = std::env::temp_dir().join(format!("patchboard-fuzz-recordings-{}", std::process::id()));
        std::fs::create_dir_all(&d).expect("a scratch directory");
        d
    })
}

fuzz_target!(|data: &[u8]| {
    let (manifest, csv) = match data.iter().position(|&b| b == 0xFF) {
        Some(i) => (&data[..i], &data[i + 1..]),
        None => (data, &b""[..]),
    };
    let d = dir();
    std::fs::write(d.join("recordings.yaml"), manifest).expect("write the manifest");
    std::fs::write(d.join("a.csv"), csv).expect("write the CSV");
    let _ = RecordingSet::load(d);
});
