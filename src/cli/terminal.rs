//! Human-readable output: everything the tool prints for a person (tables, messages, errors,
//! warnings) passes through [`Visible`], so no input (a task name, a file name, a field quoted in an
//! error) can send a raw control or invisible formatting character to the terminal. Line breaks
//! are the only control character kept; the others are spelt `\u{..}` by
//! [`graspless::io::visible`].

use std::io::{StderrLock, StdoutLock, Write};

/// A writer that spells out hidden characters (see the module docs) before they reach `inner`.
/// Bytes that are not UTF-8 become U+FFFD; a character split across two writes is kept until
/// it is complete.
pub(crate) struct Visible<W: Write> {
    inner: W,
    /// The start of a character whose remaining bytes have not arrived yet (at most 3 bytes).
    pending: Vec<u8>,
}

impl<W: Write> Visible<W> {
    pub(crate) fn new(inner: W) -> Self {
        Self {
            inner,
            pending: Vec::new(),
        }
    }

    fn emit(&mut self, text: &str) -> std::io::Result<()> {
        for (i, line) in text.split('\n').enumerate() {
            if i > 0 {
                self.inner.write_all(b"\n")?;
            }
            self.inner
                .write_all(graspless::io::visible(line).as_bytes())?;
        }
        Ok(())
    }
}

impl<W: Write> Write for Visible<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.pending.extend_from_slice(buf);
        let mut bytes = std::mem::take(&mut self.pending);
        let mut start = 0;
        while start < bytes.len() {
            match std::str::from_utf8(&bytes[start..]) {
                Ok(text) => {
                    let text = text.to_string();
                    self.emit(&text)?;
                    start = bytes.len();
                }
                Err(e) => {
                    let valid = e.valid_up_to();
                    let text = std::str::from_utf8(&bytes[start..start + valid])
                        .expect("the prefix is valid")
                        .to_string();
                    self.emit(&text)?;
                    match e.error_len() {
                        Some(bad) => {
                            self.emit("\u{FFFD}")?;
                            start += valid + bad;
                        }
                        None => {
                            // An incomplete character at the end: wait for the rest.
                            bytes.drain(..start + valid);
                            self.pending = bytes;
                            return Ok(buf.len());
                        }
                    }
                }
            }
        }
        Ok(buf.len())
    }

    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// `value` as one line for a person: every control character, the line break too, spelt `\u{..}`
/// (names and file names interpolated into a line).
pub(crate) fn shown(value: impl std::fmt::Display) -> String {
    graspless::io::visible(&value.to_string()).into_owned()
}

/// Standard output for a person.
pub(crate) fn stdout() -> Visible<StdoutLock<'static>> {
    Visible::new(std::io::stdout().lock())
}

/// Standard error for a person.
pub(crate) fn stderr() -> Visible<StderrLock<'static>> {
    Visible::new(std::io::stderr().lock())
}

/// `eprintln!` through [`Visible`]; a failed write to standard error is ignored (there is nowhere
/// left to report it).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!($crate::cli::terminal::stderr(), $($arg)*);
    }};
}
pub(crate) use say;

#[cfg(test)]
mod tests {
    use super::*;

    fn through(parts: &[&[u8]]) -> String {
        let mut out = Visible::new(Vec::new());
        for p in parts {
            out.write_all(p).unwrap();
        }
        String::from_utf8(out.inner).unwrap()
    }

    #[test]
    fn controls_are_spelt_and_lines_kept() {
        let s = through(&["task \u{1b}[31mred\u{7}\r\n\u{202e}x\n".as_bytes()]);
        assert_eq!(s, "task \\u{1b}[31mred\\u{7}\\u{d}\n\\u{202e}x\n");
    }

    #[test]
    fn characters_split_across_writes_survive_and_bad_bytes_are_replaced() {
        let e = "é\u{2028}".as_bytes();
        assert_eq!(through(&[&e[..1], &e[1..3], &e[3..]]), "é\\u{2028}");
        assert_eq!(through(&[b"a\xffb"]), "a\u{FFFD}b");
    }
}
