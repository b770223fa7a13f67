//! `junit.xml` (one test case per summary row, for CI test reporters) and its XML escaping.
//! `summary.json` is [`crate::report::json`].

use crate::analysis::Analysis;
use crate::rows::Results;

/// Escape text for XML 1.0 content and attributes (characters XML cannot hold become U+FFFD).
pub fn xml(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(ch),
            c if (c as u32) < 0x20 || c == '\u{FFFE}' || c == '\u{FFFF}' => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

/// `junit.xml`: a test suite per case, a test case per summary row (failing unexpectedly: a
/// failure carrying the worst input and the repro command; failing as declared: skipped),
/// plus the expected failures that now pass and the regressions, as failures.
/// An XML attribute value: [`xml`], and line breaks and tabs as character references, so a
/// parser keeps them (raw ones in an attribute are normalised to spaces).
pub fn xml_attr(s: &str) -> String {
    xml(s).replace('\n', "&#10;").replace('\r', "&#13;").replace('\t', "&#9;")
}

/// A JUnit classname without dots (CI viewers split classnames at dots into packages).
fn classname(s: &str) -> String {
    s.replace('.', "_")
}

/// `junit.xml`: one test suite per case, one test case per summary row.
pub fn junit(r: &Results, a: &Analysis) -> String {
    use std::fmt::Write as _;
    let env = &r.env;
    // Every suite carries when, where and from what it ran (JUnit's testsuite attributes and
    // properties): the run's start, host, commit, branch, seed and shard.
    let stamp = env.date.trim_end_matches('Z');
    let props = {
        let mut p = String::from("<properties>");
        for (k, v) in [
            ("commit", env.commit.clone()),
            ("branch", env.branch.clone()),
            ("seed", env.seed.to_string()),
            ("shard", env.shard.clone().unwrap_or_else(|| "unsharded".into())),
            ("surfbench", env.version.clone()),
            ("run_id", env.run_id.clone()),
        ] {
            let _ = write!(p, "<property name=\"{k}\" value=\"{}\"/>", xml_attr(&v));
        }
        p + "</properties>"
    };
    let suite_attrs = format!("timestamp=\"{}\" hostname=\"{}\" time=\"0\"", xml_attr(stamp), xml_attr(&env.host));
    let mut suites = String::new();
    let (mut tests, mut failures, mut skipped) = (0, 0, 0);
    for case in crate::numeric::unique(a.summary.iter().map(|x| x.case.as_str())) {
        let (mut body, mut t, mut f, mut s) = (String::new(), 0, 0, 0);
        for x in a.summary.iter().filter(|x| x.case == case) {
            t += 1;
            let name = format!("{} {} [{}, {}]", x.label, x.method, x.oracle, x.metric);
            let _ = write!(body, "<testcase classname=\"{}\" name=\"{}\" time=\"0\">", xml_attr(&classname(&x.case)), xml_attr(&name));
            let msg = format!("{} of {} fail; max error {:e}", x.fail, x.n, x.err_max);
            if a.expected.fails_unexpectedly(x) {
                f += 1;
                let _ = write!(
                    body,
                    "<failure type=\"unexpected-failure\" message=\"{}\">worst surface: {}\nworst input: {}\nreproduce: {}</failure>",
                    xml_attr(&msg),
                    xml(&x.worst_surface),
                    xml(&x.worst_input),
                    xml(&x.repro)
                );
            } else if x.fail > 0 {
                s += 1;
                let _ = write!(body, "<skipped message=\"{}\"/>", xml_attr(&format!("expected failure (declared in expect_fail): {msg}")));
            }
            body.push_str("</testcase>");
        }
        let _ = write!(
            suites,
            "<testsuite name=\"{}\" tests=\"{t}\" failures=\"{f}\" skipped=\"{s}\" errors=\"0\" {suite_attrs}>{props}{body}</testsuite>",
            xml_attr(case)
        );
        (tests, failures, skipped) = (tests + t, failures + f, skipped + s);
    }
    let mut extra = |suite: &str, cases: Vec<(String, String)>| {
        if cases.is_empty() {
            return;
        }
        let mut body = String::new();
        for (name, msg) in &cases {
            let _ = write!(
                body,
                "<testcase classname=\"{}\" name=\"{}\" time=\"0\"><failure message=\"{}\"/></testcase>",
                xml_attr(&classname(suite)),
                xml_attr(name),
                xml_attr(msg)
            );
        }
        let _ = write!(
            suites,
            "<testsuite name=\"{}\" tests=\"{n}\" failures=\"{n}\" skipped=\"0\" errors=\"0\" {suite_attrs}>{props}{body}</testsuite>",
            xml_attr(suite),
            n = cases.len()
        );
        tests += cases.len();
        failures += cases.len();
    };
    extra(
        "expected-failures-that-now-pass",
        a.outcome.unexpected_passes.iter().map(|g| (g.to_string(), "declared in expect_fail, but every check passes".into())).collect(),
    );
    if let Some((base, regs)) = &a.regressions {
        extra(
            "regressions",
            regs.iter().map(|x| (x.key.to_string(), format!("{} against {base}: {} → {}", x.kind.name(), x.base, x.new))).collect(),
        );
    }
    format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"surfbench\" tests=\"{tests}\" failures=\"{failures}\" skipped=\"{skipped}\" errors=\"0\" time=\"{:.3}\" timestamp=\"{}\">{suites}</testsuites>\n",
        env.run_seconds,
        xml_attr(stamp)
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn attribute_values_keep_their_line_breaks() {
        assert_eq!(super::xml_attr("a\nb\t<c>\"d\""), "a&#10;b&#9;&lt;c&gt;&quot;d&quot;");
        assert_eq!(super::classname("case.v2"), "case_v2");
    }
}
