//! For teachers (issue #18): grading a class, the hints for common mistakes, the
//! equivalence classes of wrong answers, hostile CSV files, and the kinder answer parser.

use crate::common;

use common::{run, tmpdir};
use std::path::Path;
use surfbench::exercise::{check, grade, hints, Id, Verdict};

/// The hint an answer gets (its feedback beyond the verdict).
fn hint_of(id: &str, answer: &str) -> (bool, String) {
    let v = check(id, Some(answer), 0).unwrap_or_else(|e| panic!("{id} `{answer}`: {e}"));
    (v == Verdict::Correct, hints::hint(Id::parse(id).unwrap(), answer, &v, 0).unwrap_or_default())
}

#[test]
fn each_common_mistake_gets_its_hint() {
    let cases: [(&str, &str, bool, &str); 9] = [
        ("2", "[0, 0, 0]", false, "the zero vector"),
        ("2", "0*cross(dD(s), v)", false, "the zero vector"),
        ("2", "cross(v, dD(s))", true, "opposite orientation"),
        ("5a", "[-0.5, -1, -2]", true, "opposite orientation"),
        ("3", "cross(dD(s), Q - D(s))", true, "omits the factor (1 − t)"),
        ("2", "cross(D(s), v)", false, "D in place of D′"),
        ("3", "cross(D(s), Q - D(s))", false, "D in place of D′"),
        ("5b", "((x-1)*cos(pi/6) - (y-3)*sin(pi/6))*((x-1)*sin(pi/6) + (y-3)*cos(pi/6))*(z-2) - 1", false, "rotation by −θ"),
        (
            "5b",
            "((x*cos(pi/6) + y*sin(pi/6)) - 1)*((-x*sin(pi/6) + y*cos(pi/6)) - 3)*(z - 2) - 1",
            false,
            "translation applied before the rotation",
        ),
    ];
    for (id, answer, correct, want) in cases {
        let (ok, h) = hint_of(id, answer);
        assert_eq!(ok, correct, "{id} `{answer}`: {h}");
        assert!(h.contains(want), "{id} `{answer}`: the hint is `{h}`, wanted `{want}`");
    }
    // A right answer in the lecture's orientation, with its factor, gets no note; an
    // unknown mistake gets no invented hint.
    assert_eq!(hint_of("3", "(1-t)*cross(dD(s), Q - D(s))"), (true, String::new()));
    assert_eq!(hint_of("2", "cross(dD(s), v) + v").1, "");
}

fn write(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

#[test]
fn a_class_is_graded_with_its_wrong_answers_in_equivalence_classes() {
    let d = tmpdir("grade-class");
    let mut csv = String::from("student,exercise,answer\n");
    // Three ways of writing D in place of D′ (one class), two of the zero vector, one right.
    for (i, a) in ["cross(D(s), v)", "cross(D(s),v)", "-2*cross(v, D(s))", "[0,0,0]", "0*v", "cross(dD(s), v)"].iter().enumerate() {
        csv += &format!("s{i},2,\"{a}\"\n");
    }
    let file = write(&d, "class.csv", &csv);
    let out = d.join("out");
    let (code, stdout, err) = run(&["exercise", "grade", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(stdout.contains("graded 6 rows") && stdout.contains("1 correct, 5 incorrect"), "{stdout}");
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("| 3 | `cross(D(s),v)` | D in place of D′"), "the class, its shortest common answer:\n{summary}");
    assert!(summary.contains("| 2 |") && summary.contains("the zero vector"), "{summary}");
    let grades = std::fs::read_to_string(out.join("grades.csv")).unwrap();
    assert!(grades.starts_with("student,exercise,verdict,score,feedback\n"), "{grades}");
    assert!(grades.contains("s5,2,correct,1,"), "{grades}");
    let gs: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("gradescope/s5.json")).unwrap()).unwrap();
    assert_eq!((gs["score"].as_u64(), gs["max_score"].as_u64(), gs["tests"][0]["status"].as_str()), (Some(1), Some(1), Some("passed")));
    // Deterministic for a seed: a second run gives the same files.
    let again = d.join("again");
    assert_eq!(run(&["exercise", "grade", &file, "--out", again.to_str().unwrap()]).0, Some(0));
    for f in ["grades.csv", "summary.md"] {
        assert_eq!(std::fs::read(out.join(f)).unwrap(), std::fs::read(again.join(f)).unwrap(), "{f}");
    }
}

#[test]
fn a_hostile_csv_never_stops_the_batch() {
    let d = tmpdir("grade-hostile");
    let mut csv = String::from("student,exercise,answer\n");
    csv += &format!("big,2,\"{}\"\n", "x".repeat(10 << 20)); // a 10 MB field
    csv += "quote,2,\"cross(dD(s), v)\"oops\"\n"; // bad quoting
    csv += "short,2\n"; // a missing field
    csv += "bytes,2,\"\u{feff}cross(dD(s), v)\"\n";
    for i in 0..100_000 {
        csv += &format!("r{i},{},\"cross(dD(s), v)\"\n", if i % 2 == 0 { "2" } else { "5a" });
    }
    let file = write(&d, "hostile.csv", &csv);
    let out = d.join("out");
    let (code, stdout, err) = common::run_bounded(&["exercise", "grade", &file, "--out", out.to_str().unwrap()], 300);
    assert_eq!(code, Some(0), "{err}");
    assert!(stdout.contains("graded 100004 rows"), "{stdout}");
    let rows: Vec<Vec<String>> = csv::Reader::from_path(out.join("grades.csv"))
        .unwrap()
        .records()
        .map(|r| r.unwrap().iter().map(str::to_string).collect())
        .collect();
    let row = |student: &str| rows.iter().find(|r| r[0] == student).unwrap_or_else(|| panic!("no row for {student}")).clone();
    assert!(
        row("big")[2] == "invalid" && row("big")[4].starts_with("line 2: a field of 10485760 bytes"),
        "the 10 MB field: {:?}",
        &row("big")[..3]
    );
    assert_eq!(row("quote")[2], "invalid", "bad quoting");
    assert!(row("short")[4].starts_with("line 4: the row has 2 fields"), "{:?}", row("short"));
    assert_eq!((row("r0")[2].as_str(), row("r1")[2].as_str()), ("correct", "invalid"), "the rows after the bad ones");
    // A file without the columns is refused as a whole (exit 2), nothing written.
    let bad = write(&d, "bad.csv", "name,answer\nx,y\n");
    let (code, _, err) = run(&["exercise", "grade", &bad, "--out", d.join("none").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("bad.csv: line 1: the header must name the columns student, exercise and answer"), "{err}");
    assert!(!d.join("none").exists());
    // A folder that is not ours is not replaced.
    std::fs::create_dir_all(d.join("thesis")).unwrap();
    std::fs::write(d.join("thesis/thesis.tex"), "x").unwrap();
    let (code, _, err) = run(&["exercise", "grade", &file, "--out", d.join("thesis").to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(d.join("thesis/thesis.tex").exists());
}

#[test]
fn the_parser_accepts_what_students_write_and_points_at_errors() {
    for (id, a) in [
        ("4", "cross((1-t)*dU1 + t*dU2, U2 - U1)"),
        ("5b", "((x-1)*cos(pi/6) + (y-3)*sin(pi/6))*(-(x-1)*sin(pi/6) + (y-3)*cos(pi/6))*(z-2) - 1 = 0"),
        ("5b", "((x-1)*cos(pi/6) + (y-3)*sin(pi/6))*(-(x-1)*sin(pi/6) + (y-3)*cos(pi/6))*(z-2) = 1"),
        ("2", "2cross(dD(s), v)"),
        ("2", "cross(D'(s), v)"),
        ("3", "(1-t)*cross(D'(s), Q - D(s))"),
    ] {
        assert_eq!(check(id, Some(a), 0), Ok(Verdict::Correct), "{id} `{a}`");
    }
    let (code, _, err) = run(&["exercise", "2", "--answer", "cross(dD(s), w)"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("  cross(dD(s), w)\n               ^"), "no caret under the spot:\n{err}");
    let (code, _, err) = run(&["exercise", "1b", "--answer", "foo"]);
    assert_eq!(code, Some(2), "an answer to a show-that exercise is an error");
    assert!(err.contains("takes no answer"), "{err}");
    let _ = grade::MAX_FIELD;
}
