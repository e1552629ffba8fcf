//! Text from a user (task, script and scene names, file names, messages that quote them) made safe
//! for each place it is written to.
//!
//! Names are kept exactly as given in the data (a plan file's `task` is the task's `name`); only
//! where they are *shown* are they escaped:
//! - the terminal (tables, errors, warnings): [`visible`] spells every control character and every
//!   invisible formatting character (line and paragraph separators, bidirectional overrides and
//!   marks, zero-width characters, the byte-order mark) as `\u{..}`, so no input can move the
//!   cursor, colour the terminal, reorder a line or hide text;
//! - XML and HTML (storyboard, sweep chart, viewer): [`xml_text`] is [`visible`] followed by the
//!   five entity escapes (XML 1.0 forbids most control characters even as references);
//! - Graphviz DOT: [`dot_string`] is [`visible`] with `\` and `"` escaped;
//! - JSON: [`to_json`] writes every such character (and `<`, so JSON can sit in an HTML `<script>`)
//!   as a `\uXXXX` escape: the same JSON value, plain on any terminal.
//!
//! CSV output holds no user text (numbers and mode letters only).

use std::borrow::Cow;

use serde::Serialize;

/// True for characters that a terminal or a reader must not receive raw: Unicode controls (C0,
/// DEL, C1) and the invisible format characters that break lines, reorder text or hide it.
fn is_hidden(c: char) -> bool {
    c.is_control()
        || matches!(c,
            '\u{061C}'                 // Arabic letter mark
            | '\u{180E}'               // Mongolian vowel separator
            | '\u{200B}'..='\u{200F}'  // zero-width space/joiners, LRM, RLM
            | '\u{2028}'..='\u{202E}'  // line/paragraph separators, bidi embeddings and overrides
            | '\u{2060}'..='\u{206F}'  // word joiner, invisible operators, bidi isolates
            | '\u{FEFF}'               // byte-order mark
            | '\u{FFF9}'..='\u{FFFB}'  // interlinear annotation
            | '\u{FFFE}' | '\u{FFFF}') // non-characters (forbidden in XML)
}

/// `s` with every control and invisible formatting character written as `\u{hex}` (newlines and
/// tabs too: a name is one line). Borrowed when nothing needs escaping.
pub fn visible(s: &str) -> Cow<'_, str> {
    if !s.chars().any(is_hidden) {
        return Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 16);
    for c in s.chars() {
        if is_hidden(c) {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// Text for XML and HTML element content and attribute values: [`visible`], then `&`, `<`, `>`,
/// `"` and `'` as entities. Always well-formed XML 1.0 character data.
pub fn xml_text(s: &str) -> String {
    escape_markup(&visible(s))
}

/// `&`, `<`, `>`, `"` and `'` as entities, nothing else changed: for text the program itself
/// holds (a licence, with its line breaks), which has no control character to replace.
pub(crate) fn escape_markup(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The inside of a Graphviz DOT quoted string: [`visible`], then `\` and `"` escaped and `&` as
/// `&amp;` (Graphviz reads entities in labels: `&amp;` would be drawn as `&`).
pub fn dot_string(s: &str) -> String {
    let v = visible(s);
    let mut out = String::with_capacity(v.len() + 8);
    for c in v.chars() {
        match c {
            '\\' | '"' => {
                out.push('\\');
                out.push(c);
            }
            '&' => out.push_str("&amp;"),
            c => out.push(c),
        }
    }
    out
}

/// JSON of `value` (pretty-printed or on one line) in which every hidden character and every `<`
/// is a `\uXXXX` escape. Outside strings JSON holds only ASCII punctuation, digits, letters and
/// whitespace, so the replacement happens inside strings only and gives the same value.
pub fn to_json<T: Serialize + ?Sized>(value: &T, pretty: bool) -> serde_json::Result<String> {
    let json = if pretty {
        serde_json::to_string_pretty(value)?
    } else {
        serde_json::to_string(value)?
    };
    if !json.chars().any(|c| c == '<' || is_hidden(c)) {
        return Ok(json);
    }
    let mut out = String::with_capacity(json.len() + 16);
    for c in json.chars() {
        // serde_json escapes C0 controls itself, so a raw '\n' or '\t' here is its own layout.
        if c == '<' || (is_hidden(c) && !matches!(c, '\n' | '\t' | '\r')) {
            // Every hidden character lies in the Basic Multilingual Plane: one UTF-16 unit.
            out.push_str(&format!("\\u{:04x}", c as u32));
        } else {
            out.push(c);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    const AWKWARD: &str =
        "a\u{1}b\u{1b}[31m\u{7} \\ \" ' <&> \u{2028} \u{202e}RTL\u{200f} x\u{7f}\u{85}\u{feff}";

    #[test]
    fn visible_text_has_no_hidden_character_and_keeps_the_rest() {
        let v = visible(AWKWARD);
        assert!(!v.chars().any(is_hidden), "{v}");
        assert!(v.starts_with("a\\u{1}b\\u{1b}[31m\\u{7} \\ \" ' <&> \\u{2028} \\u{202e}RTL"));
        assert!(matches!(visible("plain name é ✓"), Cow::Borrowed(_)));
        assert_eq!(visible("two\nlines\t"), "two\\u{a}lines\\u{9}");
    }

    #[test]
    fn xml_text_is_well_formed_character_data() {
        let x = xml_text(AWKWARD);
        for c in x.chars() {
            // XML 1.0 Char production, and no markup character.
            let ok = matches!(c, '\u{20}'..='\u{D7FF}' | '\u{E000}'..='\u{FFFD}' | '\u{10000}'..)
                && !matches!(c, '<' | '>' | '"' | '\'');
            assert!(ok, "{c:?} in {x}");
        }
        assert!(x.contains("&lt;&amp;&gt;") && x.contains("&quot;") && x.contains("&#39;"));
        // Every '&' starts an entity.
        for (i, _) in x.match_indices('&') {
            let rest = &x[i..];
            assert!(
                ["&amp;", "&lt;", "&gt;", "&quot;", "&#39;"]
                    .iter()
                    .any(|e| rest.starts_with(e))
            );
        }
    }

    #[test]
    fn dot_strings_cannot_end_early() {
        let d = dot_string("tumble\\");
        assert_eq!(d, "tumble\\\\");
        let d = dot_string(AWKWARD);
        // Outside escapes there is no quote: every '"' is preceded by an odd run of backslashes.
        let b = d.as_bytes();
        for (i, &c) in b.iter().enumerate() {
            if c == b'"' {
                let run = b[..i].iter().rev().take_while(|&&x| x == b'\\').count();
                assert_eq!(run % 2, 1, "{d}");
            }
        }
        assert!(!d.chars().any(is_hidden));
    }

    #[test]
    fn json_escapes_keep_the_value() {
        let value = serde_json::json!({ "task": AWKWARD, "n": 1 });
        for pretty in [false, true] {
            let json = to_json(&value, pretty).unwrap();
            assert!(
                !json
                    .chars()
                    .any(|c| c == '<' || (is_hidden(c) && c != '\n'))
            );
            let back: serde_json::Value = serde_json::from_str(&json).unwrap();
            assert_eq!(back, value);
        }
        assert_eq!(to_json(&"plain", false).unwrap(), "\"plain\"");
    }
}
