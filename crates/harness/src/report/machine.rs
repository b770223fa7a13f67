//! Machine-readable outputs: `summary.json` (totals, verdict, environment, regressions, and
//! per-formula and per-method figures; also `surfbench run --format json`) and `junit.xml`
//! (one test case per summary row, for CI test reporters).
//!
//! JSON has no ∞: a non-finite number is written as the string `"inf"`, `"-inf"` or `"nan"`.

use crate::analysis::Analysis;
use crate::numeric::stats::summarize;
use crate::rows::table::Group;
use crate::rows::{CheckTable, Results};
use serde_json::{json, Value};

/// A number for JSON: finite as a number, else `"inf"`, `"-inf"`, `"nan"`.
pub fn jnum(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else if x.is_nan() {
        json!("nan")
    } else if x > 0.0 {
        json!("inf")
    } else {
        json!("-inf")
    }
}

fn group(g: &crate::run::Group) -> Value {
    json!({ "case": g.case, "surface": g.surface, "formula": g.formula, "method": g.method })
}

/// Statistics of rows grouped by a key, in first-appearance order (from the group digests).
fn figures(checks: &CheckTable, key: impl Fn(&Group) -> (String, String), name: &str) -> Vec<Value> {
    checks
        .gathered(key)
        .into_iter()
        .map(|(k, g)| {
            let s = summarize(&g.iter().flat_map(|c| c.errors.iter().copied()).collect::<Vec<_>>());
            let fail: usize = g.iter().map(|c| c.fail).sum();
            let n: usize = g.iter().map(|c| c.n).sum();
            json!({ name: k.0, "metric": k.1, "n": n, "fail": fail, "err_max": jnum(s.max), "err_p99": jnum(s.p99), "err_median": jnum(s.median) })
        })
        .collect()
}

/// `summary.json`.
pub fn summary_json(r: &Results, a: &Analysis) -> String {
    let fails = r.checks.failed();
    let expected = a.expected.failing_as_declared;
    let mut areas: Vec<Value> = vec![];
    for x in &a.expected.areas {
        let (n, pass, ex) = (x.n, x.pass, x.fail_expected);
        let f = x.fail_expected + x.fail_unexpected;
        areas.push(json!({ "area": x.area, "checks": n, "pass": pass, "fail_expected": ex, "fail_unexpected": f - ex, "unconditioned": n - pass - f }));
    }
    let regressions = a.regressions.as_ref().map(|(base, regs)| {
        json!({
            "baseline": base,
            "rows": regs.iter().map(|x| json!({ "kind": x.kind.name(), "key": x.key, "base": x.base, "new": x.new, "ratio": jnum(x.ratio) })).collect::<Vec<_>>(),
        })
    });
    let summary: Vec<Value> = a
        .summary
        .iter()
        .map(|x| {
            json!({
                "case": x.case, "formula": x.formula, "method": x.method, "oracle": x.oracle, "metric": x.metric.name(),
                "n": x.n, "pass": x.pass, "fail": x.fail, "unconditioned": x.unconditioned,
                "err_max": jnum(x.err_max), "err_p99": jnum(x.err_p99), "err_median": jnum(x.err_median),
                "worst_input": x.worst_input, "worst_surface": x.worst_surface, "repro": x.repro,
            })
        })
        .collect();
    let v = json!({
        "surfbench": env!("CARGO_PKG_VERSION"),
        "status": if a.exit_code() == 0 { "pass" } else { "fail" },
        "exit_code": a.exit_code(),
        "environment": r.env,
        "totals": {
            "checks": r.checks.len(),
            "pass": r.checks.passed(),
            "unconditioned": r.checks.unconditioned(),
            "fail": fails,
            "fail_expected": expected,
            "fail_unexpected": fails - expected,
            "unexpected_failure_groups": a.outcome.unexpected_failures.len(),
            "unexpected_passes": a.outcome.unexpected_passes.len(),
            "regressions": a.regressions.as_ref().map(|(_, x)| x.len()),
            "findings": a.findings.len(),
        },
        "areas": areas,
        "unexpected_failures": a.outcome.unexpected_failures.iter().map(group).collect::<Vec<_>>(),
        "unexpected_passes": a.outcome.unexpected_passes.iter().map(group).collect::<Vec<_>>(),
        "stale_expectations": a.outcome.stale,
        "regressions": regressions,
        "formulas": figures(&r.checks, |c| (c.label.to_string(), c.metric.to_string()), "formula"),
        "methods": figures(&r.checks, |c| (c.method.to_string(), c.metric.to_string()), "method"),
        "summary": summary,
    });
    serde_json::to_string_pretty(&v).unwrap_or_else(|_| "{}".into()) + "\n"
}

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
            let name = format!("{} {} [{}, {}]", x.formula, x.method, x.oracle, x.metric);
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
            regs.iter().map(|x| (x.key.clone(), format!("{} against {base}: {} → {}", x.kind.name(), x.base, x.new))).collect(),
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
