//! Reading an input file the way every loader of the project must: only a regular file (a
//! FIFO would block for ever, `/dev/zero` would fill the memory), no larger than a limit the
//! caller states, as UTF-8 text, a leading byte-order mark dropped. Each failure is a located
//! diagnostic that says what to do.

use crate::diag::{Diagnostic, Location};
use std::io::Read;
use std::path::Path;

/// The largest patch, mod, parameter file or manifest read: far beyond any real one.
pub const TEXT_LIMIT: u64 = 16 << 20;

/// Reads `path` as text; `what` names the file in messages ("the patch", "a recording").
pub fn read_text(path: &Path, what: &str, limit: u64) -> Result<String, Diagnostic> {
    read(path, what, limit, None)
}

/// Reads a file that another file names (`base:`, `parameters:`, `mods:`): a file that cannot
/// be read at all is reported where it is named (`named_at`), with its path; a problem inside
/// it, in it.
pub fn read_named(path: &Path, what: &str, limit: u64, named_at: &Location) -> Result<String, Diagnostic> {
    read(path, what, limit, Some(named_at))
}

fn read(path: &Path, what: &str, limit: u64, named_at: Option<&Location>) -> Result<String, Diagnostic> {
    // A problem with the file as a whole: where it is named, if it is, else the file itself.
    let whole = |message: String, help: &str| {
        let (at, subject) = match named_at {
            Some(at) => (at.clone(), format!("{what} {}", path.display())),
            None => (Location::file(path), what.to_string()),
        };
        Diagnostic::new(at, message.replace("{}", &subject)).help(help)
    };
    let meta = std::fs::metadata(path).map_err(|e| {
        whole(
            format!("cannot read {{}}: {e}"),
            "check the path; paths inside a patch or a manifest are relative to that file",
        )
    })?;
    if !meta.is_file() {
        let kind = if meta.is_dir() { "a directory" } else { "not a regular file (a device, a FIFO or a socket)" };
        return Err(whole(format!("{{}} is {kind}"), "name a regular file"));
    }
    if meta.len() > limit {
        return Err(whole(
            format!("{{}} is {} bytes, more than the {limit} this reads", meta.len()),
            "is this the right file? split or decimate it",
        ));
    }
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    std::fs::File::open(path)
        .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
        .map_err(|e| whole(format!("cannot read {{}}: {e}"), "check that the file can be read"))?;
    if bytes.len() as u64 > limit {
        return Err(whole(format!("{{}} grew beyond {limit} bytes while it was read"), "read it once it is written"));
    }
    let here = |line: usize| Location { line, ..Location::file_start(path) };
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count();
        Diagnostic::new(here(line), format!("{what} is not UTF-8 text (byte {at})")).help("save it as UTF-8")
    })?;
    if let Some(at) = text.find('\0') {
        let line = 1 + text[..at].matches('\n').count();
        return Err(Diagnostic::new(here(line), format!("{what} holds a NUL byte (byte {at}): it is no text file"))
            .help("name the YAML or CSV file itself"));
    }
    Ok(match text.strip_prefix('\u{feff}') {
        Some(rest) => rest.to_string(),
        None => text,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;
    use std::sync::Arc;

    #[test]
    fn refuses_what_is_no_text_file_and_strips_a_bom() {
        let dir = std::env::temp_dir().join(format!("patchboard-input-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let at = Location::new(&Arc::new(PathBuf::from("p.yaml")), 3, 7);
        let e = read_named(&dir, "the base patch", TEXT_LIMIT, &at).unwrap_err();
        assert_eq!((e.location.line, e.location.column), (3, 7));
        assert!(e.message.starts_with("the base patch ") && e.message.ends_with("is a directory"), "{}", e.message);
        let e = read_text(Path::new("/dev/zero"), "the mod", TEXT_LIMIT).unwrap_err();
        assert_eq!(e.message, "the mod is not a regular file (a device, a FIFO or a socket)");
        let f = dir.join("bom.yaml");
        std::fs::write(&f, "\u{feff}a: 1\n").unwrap();
        assert_eq!(read_text(&f, "the patch", TEXT_LIMIT).unwrap(), "a: 1\n");
        std::fs::write(&f, "a: 1\n\0\0").unwrap();
        let e = read_text(&f, "the patch", TEXT_LIMIT).unwrap_err();
        assert_eq!(e.location.line, 2);
        assert!(read_text(&f, "the patch", 3).unwrap_err().message.contains("more than the 3"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
