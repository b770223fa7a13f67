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
    assert!(stdout.contains("graded 100004 rows (100004 read)"), "{stdout}");
    let rows: Vec<Vec<String>> = csv::Reader::from_path(out.join("grades.csv"))
        .unwrap()
        .records()
        .map(|r| r.unwrap().iter().map(str::to_string).collect())
        .collect();
    let row = |student: &str| rows.iter().find(|r| r[0] == student).unwrap_or_else(|| panic!("no row for {student}")).clone();
    assert!(row("big")[2] == "invalid" && row("big")[4].starts_with("line 2: a line of over"), "the 10 MB field: {:?}", &row("big")[..3]);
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
    // grades.csv's feedback for the same answer has the same caret.
    let d = common::tmpdir("caret");
    let file = write(&d, "c.csv", "student,exercise,answer\nann,2,\"cross(dD(s), w)\"\n");
    let (code, _, err) = run(&["exercise", "grade", &file, "-o", d.join("g").to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    let mut rd = csv::Reader::from_path(d.join("g/grades.csv")).unwrap();
    let r = rd.records().next().unwrap().unwrap();
    assert_eq!(&r[2], "invalid");
    assert!(r[4].contains("  cross(dD(s), w)\n               ^"), "no caret in grades.csv: {:?}", &r[4]);
    let (code, _, err) = run(&["exercise", "1b", "--answer", "foo"]);
    assert_eq!(code, Some(2), "an answer to a show-that exercise is an error");
    assert!(err.contains("takes no answer"), "{err}");
    let _ = grade::MAX_FIELD;
}

/// The grades of a `grades.csv`: rows of (student, exercise, verdict, score, feedback).
fn grades_csv(out: &Path) -> Vec<Vec<String>> {
    csv::Reader::from_path(out.join("grades.csv")).unwrap().records().map(|r| r.unwrap().iter().map(str::to_string).collect()).collect()
}

#[test]
fn the_grades_folder_never_deletes_its_input_and_recovers_a_killed_run() {
    let d = tmpdir("grade-folder");
    let out = d.join("grades");
    let subs = "student,exercise,answer\nann,2,\"cross(dD(s), v)\"\n";
    let file = write(&d, "class.csv", subs);
    assert_eq!(run(&["exercise", "grade", &file, "--out", out.to_str().unwrap()]).0, Some(0));
    // The submissions inside the grades folder: refused, the file kept.
    let inside = write(&out, "class.csv", subs);
    let (code, _, err) = run(&["exercise", "grade", &inside, "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("holds the input file"), "{err}");
    assert_eq!(std::fs::read_to_string(&inside).unwrap(), subs);
    std::fs::remove_file(&inside).unwrap();
    // `--out .` from inside a grades folder: refused, the grades kept.
    let o = common::bin().current_dir(&out).args(["exercise", "grade", &file, "--out", "."]).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(out.join("grades.csv").is_file() && out.join("summary.md").is_file(), "the previous grades were lost");
    // Killed while the new grades are swapped in: the next run recovers what it left.
    let mut child = common::bin()
        .args(["exercise", "grade", &file, "--out", out.to_str().unwrap()])
        .env("SURFBENCH_TEST_HOOK", "pause-in-replace")
        .env("SURFBENCH_NO_RENAME_EXCHANGE", "1")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    std::io::BufRead::read_line(&mut std::io::BufReader::new(child.stderr.as_mut().unwrap()), &mut line).unwrap();
    assert!(line.contains("paused"), "{line}");
    child.kill().unwrap();
    child.wait().unwrap();
    let hidden = || -> Vec<String> {
        std::fs::read_dir(&d)
            .unwrap()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().to_string())
            .filter(|n| n.starts_with('.'))
            .collect()
    };
    assert!(!hidden().is_empty() && !out.exists(), "the kill fell between the renames: {:?}", hidden());
    let (code, _, err) = run(&["exercise", "grade", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(err.contains("restored the previous"), "{err}");
    assert_eq!(hidden(), Vec::<String>::new(), "left behind");
    assert!(out.join("grades.csv").is_file());
}

#[test]
fn grades_are_one_per_student_and_exercise_with_a_fixed_max_score_and_safe_cells() {
    let d = tmpdir("grade-rows");
    let csv = "student,exercise,answer\n\
        ann,2,\"cross(D(s), v)\"\n\
        ann,2,\"cross(dD(s), v)\"\n\
        ann,2,\"cross(dD(s), v)\"\n\
        ann,5a,\"[0.5, 1, 2]\"\n\
        bob,2,\"cross(dD(s), v)\"\n\
        =HYPERLINK(\"http://x\"),2,\"cross(dD(s), v)\"\n\
        ,2,\"cross(dD(s), v)\"\n\
        cat,2,\"cross(dD(s), v)\n\
        dan,2,\"cross(dD(s), v)\"\n";
    let file = write(&d, "class.csv", csv);
    let out = d.join("out");
    let (code, stdout, err) = run(&["exercise", "grade", &file, "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{err}");
    assert!(stdout.contains("graded 7 rows (9 read)"), "{stdout}");
    let rows = grades_csv(&out);
    let of = |s: &str| rows.iter().filter(|r| r[0] == s).cloned().collect::<Vec<_>>();
    // Resubmissions: one grade, the last, with a note; the score does not grow.
    let ann = of("ann");
    assert_eq!(ann.len(), 2, "{ann:?}");
    assert!(ann[0][1] == "2" && ann[0][2] == "correct" && ann[0][4].contains("line 4 is graded, lines 2, 3 superseded"), "{ann:?}");
    let gs = |s: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join(format!("gradescope/{s}.json"))).unwrap()).unwrap()
    };
    assert_eq!((gs("ann")["score"].as_u64(), gs("ann")["max_score"].as_u64()), (Some(2), Some(2)));
    // Gradescope's fields (its results.json spec), and the wording of summary.md.
    let ann_gs = gs("ann");
    assert!(
        ann_gs["execution_time"].is_u64() && ann_gs["visibility"] == "visible" && ann_gs["tests"][0]["visibility"] == "visible",
        "{ann_gs}"
    );
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("## Exercise 5a\n\n1 answer: 1 correct"), "{summary}");
    assert!(summary.contains("9 rows, 7 graded"), "{summary}");
    // A skipped exercise scores 0 of the same max_score.
    let bob = gs("bob");
    assert_eq!((bob["score"].as_u64(), bob["max_score"].as_u64()), (Some(1), Some(2)), "{bob}");
    assert!(bob["tests"].as_array().unwrap().iter().any(|t| t["output"] == "no submission" && t["score"] == 0), "{bob}");
    // A formula in a cell is neutralised; an empty name is refused; an unterminated quote is
    // that row's error and never swallows the next student.
    assert_eq!(of("'=HYPERLINK(\"http://x\")").len(), 1, "{rows:?}");
    assert!(!rows.iter().any(|r| r[0].starts_with('=')), "a raw formula cell");
    let empty = of("");
    assert!(empty.len() == 1 && empty[0][2] == "invalid" && empty[0][4].contains("line 8: the student name is empty"), "{empty:?}");
    let cat = of("cat");
    assert!(cat.len() == 1 && cat[0][2] == "invalid" && cat[0][4].contains("line 9: unreadable row: an unterminated quote"), "{cat:?}");
    assert_eq!(of("dan")[0][2], "correct", "the row after the unterminated quote");
    // The cell rule itself.
    use surfbench::exercise::grade::csv_cell;
    for (i, o) in
        [("=1+1", "'=1+1"), ("+1", "'+1"), ("-1", "'-1"), ("@SUM(A1)", "'@SUM(A1)"), ("\tx", "'\tx"), ("ann", "ann"), ("a=b", "a=b")]
    {
        assert_eq!(csv_cell(i), o);
    }
}

#[test]
fn many_distinct_wrong_answers_are_grouped_near_linearly() {
    // 5 000 distinct wrong answers, in 1 000 classes of 5 equivalent forms each. Before the
    // hashing, grouping compared each new answer with every class (32 000 took 74 s; 100 000
    // take 38.6 s in a release build now, 216.6 s before, measured in one session).
    let d = tmpdir("grade-many");
    let mut csv = String::from("student,exercise,answer\n");
    for k in 0..1000 {
        for (j, form) in [
            "cross(dD(s), v) + {k}*v",
            "{k}*v + cross(dD(s), v)",
            "2*cross(dD(s), v) + {k2}*v",
            "-cross(dD(s), v) - {k}*v",
            "cross(dD(s),v)+v*{k}",
        ]
        .iter()
        .enumerate()
        {
            let a = form.replace("{k2}", &(2 * (k + 1)).to_string()).replace("{k}", &(k + 1).to_string());
            csv += &format!("s{k}-{j},2,\"{a}\"\n");
        }
    }
    let file = write(&d, "many.csv", &csv);
    let out = d.join("out");
    let (code, stdout, err) = common::run_bounded(&["exercise", "grade", &file, "--out", out.to_str().unwrap()], 300);
    assert_eq!(code, Some(0), "{err}");
    assert!(stdout.contains("0 correct, 5000 incorrect"), "{stdout}");
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    let classes = summary.lines().filter(|l| l.starts_with("| 5 | `")).count();
    assert_eq!(classes, 1000, "every class of five forms is one class");
}
