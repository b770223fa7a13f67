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
