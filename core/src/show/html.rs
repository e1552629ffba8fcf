//! The interactive viewer: one self-contained HTML file (three.js r187 embedded with its licence, the
//! plan's [`View`] as JSON), which opens from disk with no network. `#step=N` in the address selects
//! step N.

use super::colour::{FAIL, FORCE, MOTION, NONE, NOT_EXECUTING, POSITION, SLIDING, STICKING};
use super::view::View;
use crate::io::{escape_markup, xml_text};

const TEMPLATE: &str = include_str!("assets/viewer.html");
const VIEWER: &str = include_str!("assets/viewer.js");
const THREE: &str = include_str!("assets/three-subset.min.js");
const THREE_LICENSE: &str = include_str!("assets/THREE-LICENSE");

/// The viewer page of `view`.
pub fn html(view: &View) -> String {
    let colours = format!(
        r#"{{"position":"{}","force":"{}","none":"{}","sticking":"{}","sliding":"{}","motion":"{}","fail":"{}","noexec":"{}"}}"#,
        POSITION.hex(),
        FORCE.hex(),
        NONE.hex(),
        STICKING.hex(),
        SLIDING.hex(),
        MOTION.hex(),
        FAIL.hex(),
        NOT_EXECUTING.hex()
    );
    let data = crate::io::to_json(view, false).expect("a view serialises (its numbers are finite)");
    fill(
        TEMPLATE,
        &[
            ("VERSION", env!("CARGO_PKG_VERSION").to_string()),
            ("TITLE", xml_text(&view.task)),
            ("POSITION", POSITION.hex()),
            ("FORCE", FORCE.hex()),
            ("NONE", NONE.hex()),
            ("STICKING", STICKING.hex()),
            ("SLIDING", SLIDING.hex()),
            ("MOTION", MOTION.hex()),
            ("FAIL", FAIL.hex()),
            ("NOEXEC", NOT_EXECUTING.hex()),
            ("THREE_LICENSE", escape_markup(THREE_LICENSE)),
            ("DATA", data),
            ("COLOURS", colours),
            ("THREE", THREE.to_string()),
            ("VIEWER", VIEWER.to_string()),
        ],
    )
}

/// Replace each `{{NAME}}` of `template` by its value, in one pass (values are never scanned, so a
/// value containing braces stays as it is).
fn fill(template: &str, values: &[(&str, String)]) -> String {
    let mut out =
        String::with_capacity(template.len() + values.iter().map(|v| v.1.len()).sum::<usize>());
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        out.push_str(&rest[..start]);
        let after = &rest[start + 2..];
        match after.find("}}").and_then(|end| {
            let name = &after[..end];
            values.iter().find(|v| v.0 == name).map(|v| (end, &v.1))
        }) {
            Some((end, value)) => {
                out.push_str(value);
                rest = &after[end + 2..];
            }
            None => {
                out.push_str("{{");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fill_replaces_known_names_once_and_keeps_others() {
        let out = fill(
            "a {{X}} b {{Y}} c {{X}}",
            &[("X", "{{Y}}".to_string()), ("Z", "z".to_string())],
        );
        assert_eq!(out, "a {{Y}} b {{Y}} c {{Y}}");
    }

    #[test]
    fn task_names_cannot_break_out_of_the_page() {
        assert_eq!(xml_text("<b>&\""), "&lt;b&gt;&amp;&quot;");
        let value = serde_json::json!({"task": "</script><!--"});
        let json = crate::io::to_json(&value, false).unwrap();
        assert_eq!(json, r#"{"task":"\u003c/script>\u003c!--"}"#);
        let back: serde_json::Value = serde_json::from_str(&json).unwrap();
        assert_eq!(back, value);
    }
}
