//! Bounds on an XML document's shape, checked by a streaming pass (quick-xml, which urdf-rs itself
//! depends on) before the URDF reader, whose parsers recurse once per nesting level: 70,000 nested
//! elements overflowed the stack, 60,000 took 11.5 s.

use quick_xml::Reader;
use quick_xml::events::Event;

/// Deepest element nesting accepted. A URDF nests 4-6 levels (`robot/link/collision/geometry/box`).
pub const MAX_XML_DEPTH: usize = 64;

/// Most elements accepted in one document (a robot's URDF has hundreds to a few thousand; the URDF
/// reader's memory grows with them: 999,000 empty elements peaked at 626 MB).
pub const MAX_XML_ELEMENTS: usize = 100_000;

/// Largest URDF accepted (bytes): a URDF describes, it does not hold meshes; the URDF reader
/// needs about 7 times the text (a 150 MB text node peaked at 1 GB, 65 MB of attributes at 1.6 GB).
pub const MAX_URDF_BYTES: usize = 16 * 1024 * 1024;

/// `Err(message)` when `text` is longer than [`MAX_URDF_BYTES`], is not well-formed XML (as far as
/// a streaming reader sees), nests
/// deeper than [`MAX_XML_DEPTH`] or holds more than [`MAX_XML_ELEMENTS`] elements. Linear time,
/// constant stack.
pub fn check_xml_shape(text: &str) -> Result<(), String> {
    if text.len() > MAX_URDF_BYTES {
        return Err(format!(
            "{} bytes: a URDF may have at most {MAX_URDF_BYTES} (16 MB)",
            text.len()
        ));
    }
    let mut reader = Reader::from_str(text);
    let (mut depth, mut elements) = (0usize, 0usize);
    loop {
        let event = reader.read_event().map_err(|e| {
            format!(
                "not well-formed XML at byte {}: {e}",
                reader.error_position()
            )
        })?;
        match event {
            Event::Start(_) | Event::Empty(_) => {
                elements += 1;
                if elements > MAX_XML_ELEMENTS {
                    return Err(format!("more than {MAX_XML_ELEMENTS} elements"));
                }
            }
            _ => {}
        }
        match event {
            Event::Start(_) => {
                depth += 1;
                if depth > MAX_XML_DEPTH {
                    return Err(format!(
                        "elements nested deeper than {MAX_XML_DEPTH} levels (at byte {})",
                        reader.buffer_position()
                    ));
                }
            }
            Event::End(_) => depth = depth.saturating_sub(1),
            Event::Eof => return Ok(()),
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_and_count_are_bounded() {
        assert!(check_xml_shape("<robot><link><collision/></link></robot>").is_ok());
        let deep = |n: usize| "<a>".repeat(n) + &"</a>".repeat(n);
        assert!(check_xml_shape(&deep(MAX_XML_DEPTH)).is_ok());
        let e = check_xml_shape(&deep(MAX_XML_DEPTH + 1)).unwrap_err();
        assert!(e.contains("nested deeper than 64"), "{e}");
        // 70,000 levels: refused at once, on the heap-free streaming pass.
        assert!(check_xml_shape(&deep(70_000)).is_err());
        let many = format!("<r>{}</r>", "<a/>".repeat(MAX_XML_ELEMENTS));
        assert!(check_xml_shape(&many).unwrap_err().contains("more than"));
        assert!(check_xml_shape("<a><b></a>").is_err());
        let big = format!("<r>{}</r>", " ".repeat(MAX_URDF_BYTES));
        assert!(check_xml_shape(&big).unwrap_err().contains("at most"));
    }
}
