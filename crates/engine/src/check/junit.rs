//! JUnit XML for `tvdsim check`, the format CI systems (GitHub Actions reporters, GitLab, Jenkins)
//! read test results from.

use super::expect::CheckResult;

/// The checks of one scene, or why it could not run.
#[derive(Debug, Clone, PartialEq)]
pub struct SuiteCase {
    /// Scene name (the `classname` of its test cases).
    pub scene: String,
    /// Scene file (the `file` attribute).
    pub file: String,
    /// Each expectation's result (empty when the scene could not run).
    pub results: Vec<CheckResult>,
    /// Wall-clock time of the scene (s).
    pub time_s: f64,
    /// Set when the scene could not be loaded or run.
    pub error: Option<String>,
}

/// One `<testsuite name="tvdsim check">` inside `<testsuites>`:
/// - a `<testcase classname=scene name=check>` per result, with `<failure>` when it failed and the
///   detail in `<system-out>` when it passed; the scene's time is shared evenly among its cases;
/// - a single `<testcase name="run">` with `<error>` for a scene that could not run (then its
///   results, if any, follow);
/// - a passing `<testcase name="run">` for a scene that ran without expectations, so every scene
///   shows up.
pub fn junit_xml(cases: &[SuiteCase]) -> String {
    let mut body = String::new();
    let (mut tests, mut failures, mut errors) = (0usize, 0usize, 0usize);
    let mut total_time = 0.0;

    for case in cases {
        let time = if case.time_s.is_finite() && case.time_s > 0.0 {
            case.time_s
        } else {
            0.0
        };
        total_time += time;
        let count = case.results.len() + usize::from(case.error.is_some());
        let share = if count > 0 { time / count as f64 } else { time };
        let open = |name: &str, t: f64| {
            format!(
                "    <testcase classname=\"{}\" name=\"{}\" file=\"{}\" time=\"{:.3}\"",
                escape(&case.scene),
                escape(name),
                escape(&case.file),
                t
            )
        };

        if let Some(err) = &case.error {
            tests += 1;
            errors += 1;
            body.push_str(&open("run", share));
            body.push_str(&format!(
                ">\n      <error message=\"{}\" type=\"error\">{}</error>\n    </testcase>\n",
                escape(first_line(err)),
                escape(err)
            ));
        } else if case.results.is_empty() {
            tests += 1;
            body.push_str(&open("run", time));
            body.push_str("/>\n");
        }

        for r in &case.results {
            tests += 1;
            body.push_str(&open(&r.name, share));
            if r.passed {
                body.push_str(&format!(
                    ">\n      <system-out>{}</system-out>\n    </testcase>\n",
                    escape(&r.detail)
                ));
            } else {
                failures += 1;
                body.push_str(&format!(
                    ">\n      <failure message=\"{}\" type=\"expectation\">{}</failure>\n    </testcase>\n",
                    escape(&r.detail),
                    escape(&r.detail)
                ));
            }
        }
    }

    let counts = format!(
        "tests=\"{tests}\" failures=\"{failures}\" errors=\"{errors}\" time=\"{total_time:.3}\""
    );
    let mut out = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    out.push_str(&format!("<testsuites name=\"tvdsim check\" {counts}>\n"));
    out.push_str(&format!(
        "  <testsuite name=\"tvdsim check\" {counts} skipped=\"0\">\n"
    ));
    out.push_str(&body);
    out.push_str("  </testsuite>\n</testsuites>\n");
    out
}

fn first_line(s: &str) -> &str {
    s.lines().next().unwrap_or("")
}

/// Escapes text for XML attribute values and character data. Characters XML 1.0 does not allow at
/// all (most C0 controls) become U+FFFD.
pub fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Kept in attributes as character references so parsers do not normalise them away.
            '\n' => out.push_str("&#10;"),
            '\r' => out.push_str("&#13;"),
            '\t' => out.push_str("&#9;"),
            c if (c as u32) < 0x20 || c == '\u{fffe}' || c == '\u{ffff}' => out.push('\u{fffd}'),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(name: &str, passed: bool, detail: &str) -> CheckResult {
        CheckResult {
            name: name.into(),
            passed,
            detail: detail.into(),
        }
    }

    /// A small well-formedness check: tags balance and nest, attribute values are quoted, and every
    /// `&` starts a known entity or a character reference.
    fn well_formed(xml: &str) -> Result<(), String> {
        let body = xml
            .strip_prefix("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n")
            .ok_or("no XML declaration")?;
        let mut stack: Vec<String> = Vec::new();
        let mut rest = body;
        let check_text = |t: &str| -> Result<(), String> {
            if t.contains('>') {
                return Err(format!("raw > in {t:?}"));
            }
            let mut parts = t.split('&');
            parts.next();
            for p in parts {
                let ok = ["amp;", "lt;", "gt;", "quot;", "apos;"]
                    .iter()
                    .any(|e| p.starts_with(e))
                    || (p.starts_with('#')
                        && p[1..].find(';').is_some_and(|k| {
                            k > 0 && p[1..1 + k].chars().all(|c| c.is_ascii_digit())
                        }));
                if !ok {
                    return Err(format!("bad entity in {t:?}"));
                }
            }
            Ok(())
        };
        while let Some(lt) = rest.find('<') {
            check_text(&rest[..lt])?;
            rest = &rest[lt + 1..];
            // Find the end of the tag, skipping quoted attribute values.
            let mut end = None;
            let mut in_quote = false;
            for (k, c) in rest.char_indices() {
                match c {
                    '"' => in_quote = !in_quote,
                    '<' if in_quote => return Err("raw < in an attribute".into()),
                    '<' => return Err("< inside a tag".into()),
                    '>' if !in_quote => {
                        end = Some(k);
                        break;
                    }
                    _ => {}
                }
            }
            let end = end.ok_or("unterminated tag")?;
            let tag = &rest[..end];
            rest = &rest[end + 1..];
            if let Some(name) = tag.strip_prefix('/') {
                let open = stack.pop().ok_or(format!("unopened </{name}>"))?;
                if open != name {
                    return Err(format!("<{open}> closed by </{name}>"));
                }
                continue;
            }
            let self_closing = tag.ends_with('/');
            let tag = tag.trim_end_matches('/');
            let (name, attrs) = tag.split_once(' ').unwrap_or((tag, ""));
            // attrs: name="value" pairs.
            let mut a = attrs.trim();
            while !a.is_empty() {
                let eq = a
                    .find("=\"")
                    .ok_or(format!("attribute without value: {a:?}"))?;
                let v = &a[eq + 2..];
                let close = v.find('"').ok_or("unterminated attribute")?;
                check_text(&v[..close])?;
                a = v[close + 1..].trim_start();
            }
            if !self_closing {
                stack.push(name.to_string());
            }
        }
        check_text(rest)?;
        if !rest.trim().is_empty() {
            return Err("text after the root".into());
        }
        if stack.is_empty() {
            Ok(())
        } else {
            Err(format!("unclosed {stack:?}"))
        }
    }

    #[test]
    fn escaping() {
        assert_eq!(
            escape("a & b < c > d \"e\" 'f'"),
            "a &amp; b &lt; c &gt; d &quot;e&quot; &apos;f&apos;"
        );
        assert_eq!(escape("x\ny\u{1}"), "x&#10;y\u{fffd}");
        assert_eq!(escape("km/h · m/s²"), "km/h · m/s²");
    }

    #[test]
    fn counts_and_structure() {
        let cases = vec![
            SuiteCase {
                scene: "circle <60>".into(),
                file: "scenes/circle&60.ron".into(),
                results: vec![
                    result("y(5.0 s)", true, "y(5.0 s) = 2.013 m, expected [1.9, 2.1]"),
                    result("radius", false, "radius = 41.000 m, expected [30.0, 40.0]"),
                    result(
                        "outcome",
                        false,
                        "outcome = spin, expected circle (\"yaw\" > 2 & 'x')",
                    ),
                ],
                time_s: 1.5,
                error: None,
            },
            SuiteCase {
                scene: "broken".into(),
                file: "scenes/broken.ron".into(),
                results: vec![],
                time_s: 0.0,
                error: Some("scenes/broken.ron:3:5: field duration_s: Expected float\nmore".into()),
            },
            SuiteCase {
                scene: "plain".into(),
                file: "scenes/plain.ron".into(),
                results: vec![],
                time_s: 0.25,
                error: None,
            },
        ];
        let xml = junit_xml(&cases);
        well_formed(&xml).unwrap_or_else(|e| panic!("{e}\n{xml}"));
        assert!(xml.contains(
            "<testsuite name=\"tvdsim check\" tests=\"5\" failures=\"2\" errors=\"1\" time=\"1.750\" skipped=\"0\">"
        ), "{xml}");
        assert_eq!(xml.matches("<testsuite ").count(), 1);
        assert_eq!(xml.matches("<testcase ").count(), 5);
        assert_eq!(xml.matches("<failure ").count(), 2);
        assert_eq!(xml.matches("<error ").count(), 1);
        assert!(xml.contains(
            "<testcase classname=\"circle &lt;60&gt;\" name=\"radius\" file=\"scenes/circle&amp;60.ron\" time=\"0.500\">"
        ), "{xml}");
        assert!(xml.contains(
            "<failure message=\"outcome = spin, expected circle (&quot;yaw&quot; &gt; 2 &amp; &apos;x&apos;)\" type=\"expectation\">"
        ), "{xml}");
        assert!(xml.contains(
            "<testcase classname=\"broken\" name=\"run\" file=\"scenes/broken.ron\" time=\"0.000\">\n      <error message=\"scenes/broken.ron:3:5: field duration_s: Expected float\" type=\"error\">scenes/broken.ron:3:5: field duration_s: Expected float&#10;more</error>"
        ), "{xml}");
        assert!(xml.contains(
            "<testcase classname=\"plain\" name=\"run\" file=\"scenes/plain.ron\" time=\"0.250\"/>"
        ), "{xml}");
        assert!(xml.contains("<system-out>y(5.0 s) = 2.013 m, expected [1.9, 2.1]</system-out>"));
    }

    #[test]
    fn empty_suite() {
        let xml = junit_xml(&[]);
        well_formed(&xml).unwrap();
        assert!(xml.contains("tests=\"0\" failures=\"0\" errors=\"0\""));
    }

    #[test]
    fn checker_rejects_broken_xml() {
        let decl = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
        for bad in [
            "<a><b></a></b>",
            "<a x=\"1 & 2\"/>",
            "<a>x < y</a>",
            "<a>",
            "<a x=\"<\"/>",
        ] {
            assert!(well_formed(&format!("{decl}{bad}")).is_err(), "{bad}");
        }
        assert!(well_formed(&format!("{decl}<a x=\"&amp;&#10;\"><b/>t</a>")).is_ok());
    }
}
