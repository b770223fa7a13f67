//! The exercise checker from the CLI: exit statuses, messages, the hostile-answer corpus.

use crate::common;
use common::run;

use std::time::{Duration, Instant};

#[test]
fn list_explain_and_verdicts() {
    let (code, out, _) = run(&["exercise", "list"]);
    assert_eq!(code, Some(0));
    let ids: Vec<&str> = out.lines().map(|l| l.split('\t').next().unwrap()).collect();
    assert_eq!(ids, vec!["1a", "1b", "2", "3", "4", "5a", "5b", "6"]);
    for id in &ids {
        let (code, out, _) = run(&["exercise", id, "--explain"]);
        assert_eq!(code, Some(0), "{id}");
        assert!(out.contains("reference"), "{id}: {out}");
    }
    assert_eq!(run(&["exercise", "2", "--answer", "cross(dD(s), v)"]), (Some(0), "correct\n".into(), String::new()));
    let (code, out, _) = run(&["exercise", "2", "--answer", "cross(D(s), v)", "--seed", "5"]);
    assert_eq!(code, Some(1));
    assert!(
        out.starts_with("incorrect\ncounterexample: ")
            && out.contains("expected: a non-zero multiple of")
            && out.contains("student's value:"),
        "{out}"
    );
    // Reproducible with --seed.
    assert_eq!(run(&["exercise", "2", "--answer", "cross(D(s), v)", "--seed", "5"]).1, out);
    let (code, _, err) = run(&["exercise", "3", "--answer", "cross(dD(s), R)"]);
    assert_eq!(code, Some(2));
    assert!(
        err.contains("at character 14") && err.contains("unknown name `R`") && err.contains("allowed names: s, t, Q, D(s), dD(s)"),
        "{err}"
    );
    assert_eq!(run(&["exercise", "1b"]).0, Some(1), "the printed identity fails");
    assert_eq!(run(&["exercise", "6"]).0, Some(0), "H = 1/R, K = 1/R² holds");
    assert_eq!(run(&["exercise", "7", "--answer", "1"]).0, Some(2));
    assert_eq!(run(&["exercise", "2"]).0, Some(2), "an answer is needed");
}

#[test]
fn hostile_answers_exit_2_fast() {
    let corpus = include_str!("../hostile/answers.txt");
    let mut n = 0;
    for line in corpus.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()) {
        let (id, answer) = line.split_once('\t').expect("exercise<TAB>answer");
        let t0 = Instant::now();
        let (code, out, err) = run(&["exercise", id, "--answer", answer]);
        assert_eq!(code, Some(2), "{id} `{answer}`: {out}{err}");
        assert!(err.starts_with("error: ") && err.contains("allowed names"), "{id} `{answer}`: {err}");
        assert!(t0.elapsed() < Duration::from_secs(10), "{id} `{answer}` took {:?}", t0.elapsed());
        n += 1;
    }
    // A very long answer.
    let long = "s+".repeat(5000) + "s";
    assert_eq!(run(&["exercise", "2", "--answer", &long]).0, Some(2));
    assert!(n >= 15);
}

#[test]
fn huge_and_tiny_answers_are_never_judged_correct() {
    // Wrong answers that once read "correct": the parallelism test overflowed.
    for (id, a) in [("2", "[1e200, 0, 0]"), ("5a", "[1e155,0,0]"), ("3", "1e160*[1,0,0]"), ("4", "exp(400)*[0,1,0]")] {
        let (code, out, err) = run(&["exercise", id, "--answer", a]);
        assert_eq!(code, Some(1), "{id} {a}: {out}{err}");
        assert!(out.starts_with("incorrect"), "{id} {a}: {out}");
    }
    // A right answer of any size with its digits intact is correct.
    for a in ["cross(v, dD(s))*1e300", "cross(v, dD(s))*1e-300", "-7*cross(v, dD(s))"] {
        assert_eq!(run(&["exercise", "2", "--answer", a]).0, Some(0), "{a}");
    }
    // One whose digits were lost (subnormal) or overflowed cannot be judged: exit 2, not "incorrect".
    let (code, _, err) = run(&["exercise", "2", "--answer", "cross(v, dD(s))*1e-320"]);
    assert_eq!(code, Some(2));
    assert!(err.contains("cannot be checked"), "{err}");
}

#[test]
fn the_round_3_corpus_of_answers_is_judged_as_it_says() {
    // tests/hostile/round3/answers.txt: exercise, exit status, a substring, the answer.
    let corpus = include_str!("../hostile/round3/answers.txt");
    let mut n = 0;
    for line in corpus.lines().filter(|l| !l.starts_with('#') && !l.trim().is_empty()) {
        let f: Vec<&str> = line.splitn(4, '\t').collect();
        let [id, code, want, answer] = f[..] else { panic!("exercise<TAB>exit<TAB>substring<TAB>answer: {line}") };
        let (got, out, err) = run(&["exercise", id, "--answer", answer]);
        assert_eq!(got, Some(code.parse().unwrap()), "{id} `{answer}`: {out}{err}");
        assert!(out.contains(want) || err.contains(want), "{id} `{answer}`: wanted `{want}` in {out}{err}");
        n += 1;
    }
    assert!(n >= 10, "the corpus lost lines: {n}");
}

#[test]
fn the_round_3_corpus_of_class_files_is_graded_as_it_says() {
    // tests/hostile/round3/grades/NAME.csv beside NAME.expect: every row of grades.csv.
    let dir = crate::common::repo("tests/hostile/round3/grades");
    let d = crate::common::tmpdir("grade-corpus");
    let mut files = 0;
    for e in std::fs::read_dir(&dir).unwrap().flatten().filter(|e| e.path().extension().is_some_and(|x| x == "csv")) {
        let csv_file = e.path();
        let expect = std::fs::read_to_string(csv_file.with_extension("expect")).unwrap();
        let out = d.join(csv_file.file_stem().unwrap());
        let (code, _, err) = run(&["exercise", "grade", csv_file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        assert_eq!(code, Some(0), "{}: {err}", csv_file.display());
        let rows: Vec<Vec<String>> = csv::Reader::from_path(out.join("grades.csv"))
            .unwrap()
            .records()
            .map(|r| r.unwrap().iter().map(str::to_string).collect())
            .collect();
        let want: Vec<&str> = expect.lines().filter(|l| !l.starts_with('#') && !l.is_empty()).collect();
        assert_eq!(rows.len(), want.len(), "{}: {rows:?}", csv_file.display());
        for (row, w) in rows.iter().zip(want) {
            let f: Vec<&str> = w.split('\t').collect();
            assert_eq!((row[0].as_str(), row[1].as_str(), row[2].as_str()), (f[0], f[1], f[2]), "{}: {row:?}", csv_file.display());
            assert!(row[4].contains(f.get(3).copied().unwrap_or("")), "{}: {row:?} wants `{}`", csv_file.display(), f[3]);
        }
        // Every student's max_score is the assignment's (2 and 5a), resubmissions or not.
        for g in std::fs::read_dir(out.join("gradescope")).unwrap().flatten() {
            let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(g.path()).unwrap()).unwrap();
            assert_eq!(v["max_score"], 2, "{}", g.path().display());
            assert!(v["score"].as_u64().unwrap() <= 2);
        }
        files += 1;
    }
    assert!(files >= 1);
}
