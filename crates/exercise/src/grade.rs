//! Grading a class: a CSV of `student,exercise,answer` rows (untrusted: a bad row becomes an
//! `invalid` grade naming its line, never stops the batch), graded in parallel and
//! deterministically for a seed; wrong answers grouped into equivalence classes (answers
//! that agree with each other at the checker's sample points) with what each computes.

use super::hints::{diagnose, hint, profile, same, Profile};
use super::{check_id, Id, Verdict};
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Largest answer read from a CSV field (longer ones are invalid, not parsed).
pub const MAX_FIELD: usize = 2000;
/// Most rows read from one CSV.
pub const MAX_ROWS: usize = 1_000_000;

/// One row of the submissions file, or why it could not be read.
#[derive(Debug, Clone, PartialEq)]
pub struct Submission {
    /// The line of the row in the file (1 = the header).
    pub line: u64,
    pub student: String,
    pub exercise: String,
    pub answer: Result<String, String>,
}

/// The grade of one row.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Grade {
    pub student: String,
    pub exercise: String,
    /// `correct`, `incorrect` or `invalid`.
    pub verdict: &'static str,
    pub score: u8,
    pub feedback: String,
}

pub const GRADE_COLUMNS: [&str; 5] = ["student", "exercise", "verdict", "score", "feedback"];

/// Read the submissions. Err only when the file itself cannot be read or has no
/// `student`, `exercise` and `answer` columns.
pub fn read(path: &Path) -> Result<Vec<Submission>, String> {
    let shown = path.display();
    let mut r = csv::ReaderBuilder::new().flexible(true).from_path(path).map_err(|e| format!("{shown}: {e}"))?;
    let header = r.headers().map_err(|e| format!("{shown}: line 1: {e}"))?.clone();
    let col = |name: &str| header.iter().position(|h| h.trim().eq_ignore_ascii_case(name));
    let (Some(cs), Some(ce), Some(ca)) = (col("student"), col("exercise"), col("answer")) else {
        return Err(format!(
            "{shown}: line 1: the header must name the columns student, exercise and answer (it has: {})",
            header.iter().map(|h| h.chars().take(40).collect::<String>()).collect::<Vec<_>>().join(", ")
        ));
    };
    let mut out = vec![];
    let mut rec = csv::ByteRecord::new();
    loop {
        let line = r.position().line();
        match r.read_byte_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => {
                // Reported as an invalid row; the reader goes on with the next record.
                out.push(Submission {
                    line,
                    student: String::new(),
                    exercise: String::new(),
                    answer: Err(format!("line {line}: unreadable row ({e})")),
                });
                continue;
            }
        }
        if out.len() >= MAX_ROWS {
            return Err(format!("{shown}: more than {MAX_ROWS} rows; split the class into several files"));
        }
        let field = |i: usize| -> Result<String, String> {
            let b = rec.get(i).ok_or_else(|| format!("line {line}: the row has {} fields, the header {}", rec.len(), header.len()))?;
            if b.len() > MAX_FIELD {
                return Err(format!("line {line}: a field of {} bytes; accepted are at most {MAX_FIELD}", b.len()));
            }
            String::from_utf8(b.to_vec()).map_err(|_| format!("line {line}: not UTF-8"))
        };
        let short = |i: usize| field(i).map(|s| s.trim().to_string()).unwrap_or_default();
        let (student, exercise) = (short(cs), short(ce));
        let answer = field(cs).and(field(ce)).and(field(ca));
        out.push(Submission { line, student, exercise, answer });
    }
    Ok(out)
}

/// Grade one (exercise, answer); the verdict word, and the feedback.
fn grade_one(exercise: &str, answer: &str, seed: u64) -> (&'static str, String) {
    let id = match Id::parse(exercise) {
        None => {
            return (
                "invalid",
                format!(
                    "unknown exercise `{exercise}`; accepted: {}",
                    super::EXERCISES
                        .iter()
                        .filter(|e| !Id::parse(e.0).is_some_and(Id::is_statement))
                        .map(|e| e.0)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            )
        }
        Some(id) if id.is_statement() => {
            return ("invalid", format!("exercise {exercise} is a \"show that\": there is no answer to grade"))
        }
        Some(id) => id,
    };
    match check_id(id, Some(answer), seed) {
        Ok(v @ Verdict::Correct) => ("correct", hint(id, answer, &v, seed).unwrap_or_default()),
        Ok(v @ Verdict::Incorrect { .. }) => {
            let Verdict::Incorrect { point, expected, got } = &v else { unreachable!() };
            let base = format!("at {point}: expected {expected}, got {got}");
            match hint(id, answer, &v, seed) {
                Some(h) => ("incorrect", format!("{h}; {base}")),
                None => ("incorrect", base),
            }
        }
        Ok(Verdict::Statement { .. }) => ("invalid", "a show-that exercise".into()),
        Err(e) => ("invalid", e.msg.clone()),
    }
}

/// Grade every submission, in parallel; identical (exercise, answer) pairs are checked once.
/// The result is in the order of `subs` and the same for the same seed.
pub fn grade(subs: &[Submission], seed: u64) -> Vec<Grade> {
    let mut unique: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    for s in subs {
        if let Ok(a) = &s.answer {
            let n = unique.len();
            unique.entry((s.exercise.as_str(), a.as_str())).or_insert(n);
        }
    }
    let keys: Vec<(&str, &str)> = unique.keys().copied().collect();
    let done: Vec<(&'static str, String)> = keys.par_iter().map(|(e, a)| grade_one(e, a, seed)).collect();
    let result: BTreeMap<(&str, &str), &(&'static str, String)> = keys.iter().copied().zip(done.iter()).collect();
    subs.iter()
        .map(|s| {
            let (verdict, feedback) = match &s.answer {
                Ok(a) => result[&(s.exercise.as_str(), a.as_str())].clone(),
                Err(why) => ("invalid", why.clone()),
            };
            Grade { student: s.student.clone(), exercise: s.exercise.clone(), verdict, score: u8::from(verdict == "correct"), feedback }
        })
        .collect()
}

/// A class of wrong answers that agree with each other.
#[derive(Debug, Clone, PartialEq)]
pub struct Class {
    /// Rows (students) in it.
    pub size: usize,
    /// Its most common answer text.
    pub representative: String,
    /// What it computes instead, when it is a known mistake.
    pub computes: Option<String>,
}

/// The classes of the incorrect answers to `exercise`, largest first.
pub fn classes(subs: &[Submission], grades: &[Grade], exercise: &str, seed: u64) -> Vec<Class> {
    // Only a known exercise has incorrect grades (an unknown one is graded invalid).
    let Some(id) = Id::parse(exercise) else {
        return vec![];
    };
    let mut texts: BTreeMap<&str, usize> = BTreeMap::new();
    for (s, g) in subs.iter().zip(grades) {
        if g.exercise == exercise && g.verdict == "incorrect" {
            if let Ok(a) = &s.answer {
                *texts.entry(a.as_str()).or_default() += 1;
            }
        }
    }
    let profiled: Vec<(&str, usize, Option<Profile>)> = texts.par_iter().map(|(t, n)| (*t, *n, profile(id, t, seed))).collect();
    // (profile, [(text, count)])
    type Group<'a> = (Option<Profile>, Vec<(&'a str, usize)>);
    let mut groups: Vec<Group> = vec![];
    for (t, n, p) in profiled {
        match groups.iter_mut().find(|(q, _)| match (q, &p) {
            (Some(q), Some(p)) => same(q, p),
            _ => false,
        }) {
            Some((_, members)) => members.push((t, n)),
            None => groups.push((p, vec![(t, n)])),
        }
    }
    let mut out: Vec<Class> = groups
        .into_iter()
        .map(|(p, mut members)| {
            // The most common text, then the shortest, as the class's representative.
            members.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.len().cmp(&b.0.len())).then(a.0.cmp(b.0)));
            Class {
                size: members.iter().map(|m| m.1).sum(),
                representative: members[0].0.to_string(),
                computes: p.as_ref().and_then(|p| diagnose(id, p, seed)),
            }
        })
        .collect();
    out.sort_by(|a, b| b.size.cmp(&a.size).then(a.representative.cmp(&b.representative)));
    out
}

/// `summary.md`: per exercise, the counts and the classes of wrong answers.
pub fn summary_md(subs: &[Submission], grades: &[Grade], seed: u64) -> String {
    let mut s = format!(
        "# Grades\n\n{} rows, {} students, seed {seed}.\n\n",
        grades.len(),
        grades.iter().map(|g| g.student.as_str()).collect::<std::collections::BTreeSet<_>>().len()
    );
    let mut exercises: Vec<&str> =
        grades.iter().map(|g| g.exercise.as_str()).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    exercises.sort_by_key(|e| Id::parse(e).map_or(usize::MAX, |i| i as usize));
    for e in exercises {
        let mine: Vec<&Grade> = grades.iter().filter(|g| g.exercise == e).collect();
        let count = |v: &str| mine.iter().filter(|g| g.verdict == v).count();
        let shown = if e.is_empty() { "(none given)".to_string() } else { md_escape(e) };
        s += &format!(
            "## Exercise {shown}\n\n{} answers: {} correct, {} incorrect, {} invalid.\n\n",
            mine.len(),
            count("correct"),
            count("incorrect"),
            count("invalid")
        );
        let cl = classes(subs, grades, e, seed);
        if !cl.is_empty() {
            s += "Wrong answers, grouped by what they compute (answers that agree at every sample point are one class):\n\n| students | a representative answer | what it computes instead |\n|---|---|---|\n";
            for c in &cl {
                s += &format!(
                    "| {} | `{}` | {} |\n",
                    c.size,
                    md_escape(&c.representative.replace('`', "'")),
                    c.computes.as_deref().map(md_escape).unwrap_or_else(|| "not a known mistake".into())
                );
            }
            s += "\n";
        }
    }
    s
}

fn md_escape(t: &str) -> String {
    t.chars()
        .take(200)
        .map(|c| match c {
            '|' => "\\|".to_string(),
            '<' => "&lt;".to_string(),
            '>' => "&gt;".to_string(),
            '&' => "&amp;".to_string(),
            '\n' | '\r' => " ".to_string(),
            c => c.to_string(),
        })
        .collect()
}

/// A file name for a student: letters, digits, `._-` kept, others `_`, at most 100.
pub fn student_file(s: &str) -> String {
    let mut out: String = s.chars().take(100).map(|c| if c.is_ascii_alphanumeric() || "._-".contains(c) { c } else { '_' }).collect();
    if out.is_empty() || out.starts_with('.') {
        out.insert(0, '_');
    }
    out
}

/// The Gradescope `results.json` of one student: one test per graded row.
pub fn gradescope(rows: &[&Grade]) -> serde_json::Value {
    let tests: Vec<serde_json::Value> = rows
        .iter()
        .map(|g| {
            serde_json::json!({
                "name": format!("exercise {}", g.exercise),
                "score": g.score,
                "max_score": 1,
                "status": if g.score == 1 { "passed" } else { "failed" },
                "output": format!("{}{}{}", g.verdict, if g.feedback.is_empty() { "" } else { ": " }, g.feedback),
            })
        })
        .collect();
    serde_json::json!({
        "score": rows.iter().map(|g| g.score as u32).sum::<u32>(),
        "max_score": rows.len(),
        "tests": tests,
    })
}
