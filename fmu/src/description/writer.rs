//! The one XML writer: escaping, attributes and numbers, for the model description, the HTML
//! documentation ([`crate::docs`]) and the packager's SSP files.

use std::fmt::Write as _;

/// A real as `xs:double` in its shortest form that parses back to the same bits: Rust's
/// shortest round-trip digits, in plain notation for moderate magnitudes and in exponent
/// notation otherwise (so 1e-9 is not written with nine zeros).
#[must_use]
pub fn real(x: f64) -> String {
    match x {
        f64::INFINITY => "INF".into(),
        f64::NEG_INFINITY => "-INF".into(),
        _ if x.is_nan() => "NaN".into(),
        _ if x == 0.0 || (1e-4..1e15).contains(&x.abs()) => format!("{x}"),
        _ => format!("{x:e}"),
    }
}

/// `s` escaped for an XML (or HTML) attribute value or text: markup characters as entities, and the
/// whitespace characters an attribute would otherwise normalize to spaces as references.
#[must_use]
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c => out.push(c),
        }
    }
    out
}

/// ` name="value"`, with `value` escaped.
pub fn attr(out: &mut String, name: &str, value: &str) {
    let _ = write!(out, " {name}=\"{}\"", escape(value));
}

/// `open`, then each of `attributes` whose value is not empty (an optional attribute left
/// out), then `close`.
pub fn tag(out: &mut String, open: &str, attributes: &[(&str, &str)], close: &str) {
    out.push_str(open);
    for (name, value) in attributes.iter().filter(|(_, value)| !value.is_empty()) {
        attr(out, name, value);
    }
    out.push_str(close);
}
