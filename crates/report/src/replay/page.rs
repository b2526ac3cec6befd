//! The page's text: the template with the vendored three.js, the script and the data in it.

use serde_json::Value;

/// three.js's module build and OrbitControls, vendored (see `assets/three/README.md`).
pub(super) const THREE_MODULE: &str = include_str!("../../assets/three/three.module.min.js");
pub(super) const ORBIT_CONTROLS: &str = include_str!("../../assets/three/OrbitControls.js");
const TEMPLATE: &str = include_str!("page.html");
const APP: &str = include_str!("replay.js");

/// Text for an HTML element: `&`, `<` and `>` escaped.
fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The page of `data` (the JSON the script reads), titled `title`. Each marker of the template
/// is replaced once, in order, so nothing inserted is read as a marker.
pub(super) fn page(title: &str, data: &Value) -> String {
    // Inside <script> elements only `</script` could end them early: JSON escapes it as `<\/`;
    // the vendored files and the script contain none (checked by a test).
    let json = data.to_string().replace("</", "<\\/");
    let parts: [(&str, &str); 5] = [
        ("@TITLE@", &escape(title)),
        ("@THREE@", THREE_MODULE),
        ("@ORBIT@", ORBIT_CONTROLS),
        ("@DATA@", &json),
        ("@APP@", APP),
    ];
    let mut out = String::with_capacity(TEMPLATE.len() + THREE_MODULE.len() + json.len() + 64_000);
    let mut rest = TEMPLATE;
    for (marker, text) in parts {
        let (before, after) = rest
            .split_once(marker)
            .expect("the template holds each marker once, in order");
        out.push_str(before);
        out.push_str(text);
        rest = after;
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_text_cannot_end_its_script_element() {
        for (name, text) in [
            ("three.module.min.js", THREE_MODULE),
            ("OrbitControls.js", ORBIT_CONTROLS),
            ("replay.js", APP),
        ] {
            assert!(
                !text.to_ascii_lowercase().contains("</script"),
                "{name} holds </script"
            );
        }
        let data = serde_json::json!({"name": "</script><b>"});
        let html = page("a < b", &data);
        assert!(html.contains("<title>a &lt; b — spacearm replay</title>"));
        assert!(html.contains(r#"{"name":"<\/script><b>"}"#));
        assert_eq!(html.matches("</script>").count(), 5);
    }
}
