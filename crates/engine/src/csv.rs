//! The one CSV writer: rows of fields, each quoted when it holds a comma, a quote or a line
//! break (RFC 4180), numbers in their shortest exact form by the caller.

use std::borrow::Cow;
use std::io::{self, Write};

/// A field as CSV writes it.
pub fn field(s: &str) -> Cow<'_, str> {
    if s.contains([',', '"', '\n', '\r']) {
        Cow::Owned(format!("\"{}\"", s.replace('"', "\"\"")))
    } else {
        Cow::Borrowed(s)
    }
}

/// One row of `fields`, ended by a line break.
pub fn row<W: Write + ?Sized, S: AsRef<str>>(w: &mut W, fields: impl IntoIterator<Item = S>) -> io::Result<()> {
    for (k, f) in fields.into_iter().enumerate() {
        if k > 0 {
            w.write_all(b",")?;
        }
        w.write_all(field(f.as_ref()).as_bytes())?;
    }
    w.write_all(b"\n")
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_field_is_quoted_only_when_it_must_be() {
        let mut out = Vec::new();
        super::row(&mut out, ["t", "a,b", "say \"hi\"", "1.5"]).unwrap();
        assert_eq!(String::from_utf8(out).unwrap(), "t,\"a,b\",\"say \"\"hi\"\"\",1.5\n");
    }
}
