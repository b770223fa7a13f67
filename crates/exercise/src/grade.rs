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
    /// The student's name (the `student` column).
    pub student: String,
    /// The exercise id (the `exercise` column).
    pub exercise: String,
    /// The answer, or why the row could not be read.
    pub answer: Result<String, String>,
}

/// The grade of one student's exercise: of their last submission of it (an invalid row that
/// names no student is graded on its own).
#[derive(Debug, Clone, PartialEq)]
pub struct Grade {
    /// The student's name.
    pub student: String,
    /// The exercise id.
    pub exercise: String,
    /// `correct`, `incorrect` or `invalid`.
    pub verdict: &'static str,
    /// 1 for correct, 0 otherwise.
    pub score: u8,
    /// The checker's feedback.
    pub feedback: String,
    /// The line of the submission graded.
    pub line: u64,
}

/// The columns of the grades CSV.
pub const GRADE_COLUMNS: [&str; 5] = ["student", "exercise", "verdict", "score", "feedback"];

/// Longest line read whole; a longer one is an invalid row (it is skipped, never held).
pub const MAX_LINE: usize = 4 * MAX_FIELD + 64;

/// The next line (without its `\n`) and whether it was cut: of a line over [`MAX_LINE`]
/// bytes only the first are kept, the rest is consumed without being held.
fn next_line(r: &mut impl std::io::BufRead) -> std::io::Result<Option<(Vec<u8>, bool)>> {
    use std::io::{BufRead, Read};
    let mut buf = vec![];
    let n = r.by_ref().take(MAX_LINE as u64 + 1).read_until(b'\n', &mut buf)?;
    if n == 0 {
        return Ok(None);
    }
    if buf.last() == Some(&b'\n') {
        buf.pop();
        return Ok(Some((buf, false)));
    }
    if buf.len() <= MAX_LINE {
        return Ok(Some((buf, false)));
    }
    // Too long: drop the rest of the line in pieces.
    loop {
        let (done, used) = {
            let avail = r.fill_buf()?;
            if avail.is_empty() {
                break;
            }
            match avail.iter().position(|&b| b == b'\n') {
                Some(i) => (true, i + 1),
                None => (false, avail.len()),
            }
        };
        r.consume(used);
        if done {
            break;
        }
    }
    Ok(Some((buf, true)))
}

/// Split one line of the submissions file into its fields (RFC 4180 on one line: fields
/// separated by commas; a field that starts with `"` runs to the next lone `"`, and `""` is
/// a quote inside it). A row is one line, so an unterminated quote makes its own row
/// invalid and can never swallow the next student's.
/// Err: why, and the fields before the bad one.
fn split_line(line: &str) -> Result<Vec<String>, (String, Vec<String>)> {
    let mut fields = vec![];
    let mut chars = line.chars().peekable();
    loop {
        let mut f = String::new();
        if chars.peek() == Some(&'"') {
            chars.next();
            loop {
                match chars.next() {
                    None => return Err(("an unterminated quote (a field opened with `\"` is never closed on its line)".into(), fields)),
                    Some('"') if chars.peek() == Some(&'"') => {
                        chars.next();
                        f.push('"');
                    }
                    Some('"') => break,
                    Some(c) => f.push(c),
                }
            }
            match chars.next() {
                None => {
                    fields.push(f);
                    return Ok(fields);
                }
                Some(',') => fields.push(f),
                Some(c) => return Err((format!("`{c}` after a closing quote (a quote inside a quoted field is written `\"\"`)"), fields)),
            }
        } else {
            loop {
                match chars.next() {
                    None => {
                        fields.push(f);
                        return Ok(fields);
                    }
                    Some(',') => break,
                    Some(c) => f.push(c),
                }
            }
            fields.push(f);
        }
    }
}

/// Read the submissions: one row per line, in UTF-8. Err only when the file itself cannot be
/// read or has no `student`, `exercise` and `answer` columns; a bad row (an unterminated
/// quote, too few fields, an empty student name, a field over [`MAX_FIELD`] bytes, not
/// UTF-8) is a [`Submission`] whose answer is the reason, naming its line.
pub fn read(path: &Path) -> Result<Vec<Submission>, String> {
    let shown = path.display();
    let meta = std::fs::metadata(path).map_err(|e| format!("{shown}: {e}"))?;
    if !meta.is_file() {
        return Err(format!("{shown}: not a regular file (a folder, a FIFO or a device); give the CSV file of the submissions"));
    }
    let file = std::fs::File::open(path).map_err(|e| format!("{shown}: {e}"))?;
    let mut reader = std::io::BufReader::new(file);
    let mut lines = std::iter::from_fn(move || next_line(&mut reader).transpose());
    let text = |b: Vec<u8>| -> Result<String, Vec<u8>> {
        let b = if b.last() == Some(&b'\r') { b[..b.len() - 1].to_vec() } else { b };
        String::from_utf8(b).map_err(|e| e.into_bytes())
    };
    let header = match lines.next() {
        None => Err("the file is empty".to_string()),
        Some(Err(e)) => Err(e.to_string()),
        Some(Ok((_, true))) => Err(format!("a line over {MAX_LINE} bytes")),
        Some(Ok((b, false))) => {
            text(b).map_err(|_| "not UTF-8".to_string()).and_then(|h| split_line(h.trim_start_matches('\u{feff}')).map_err(|e| e.0))
        }
    }
    .map_err(|e| format!("{shown}: line 1: {e}"))?;
    let col = |name: &str| header.iter().position(|h| h.trim().eq_ignore_ascii_case(name));
    let (Some(cs), Some(ce), Some(ca)) = (col("student"), col("exercise"), col("answer")) else {
        return Err(format!(
            "{shown}: line 1: the header must name the columns student, exercise and answer (it has: {})",
            header.iter().map(|h| h.chars().take(40).collect::<String>()).collect::<Vec<_>>().join(", ")
        ));
    };
    let mut out = vec![];
    for (k, raw) in lines.enumerate() {
        let line = k as u64 + 2;
        let raw = raw.map_err(|e| format!("{shown}: line {line}: {e}"))?;
        let bad =
            |why: String| Submission { line, student: String::new(), exercise: String::new(), answer: Err(format!("line {line}: {why}")) };
        let (raw, cut) = raw;
        if cut {
            // The student and exercise, when their fields end within the part kept.
            let head = String::from_utf8_lossy(&raw).to_string();
            // Complete fields only: the last one of a cut line is partial.
            let fields = split_line(&head).map(|mut f| {
                f.pop();
                f
            });
            let fields = fields.unwrap_or_else(|e| e.1);
            let whole = |i: usize| fields.get(i).map(|f| f.trim().to_string()).unwrap_or_default();
            let mut b = bad(format!("a line of over {MAX_LINE} bytes; accepted are at most {MAX_FIELD} bytes a field"));
            (b.student, b.exercise) = (whole(cs), whole(ce));
            out.push(b);
            continue;
        }
        if raw.iter().all(|b| b.is_ascii_whitespace()) {
            continue;
        }
        if out.len() >= MAX_ROWS {
            return Err(format!("{shown}: more than {MAX_ROWS} rows; split the class into several files"));
        }
        let Ok(t) = text(raw) else {
            out.push(bad("not UTF-8".into()));
            continue;
        };
        let fields = match split_line(&t) {
            Ok(f) => f,
            Err((why, before)) => {
                let mut b = bad(format!("unreadable row: {why}"));
                let whole = |i: usize| before.get(i).map(|f| f.trim().to_string()).unwrap_or_default();
                (b.student, b.exercise) = (whole(cs), whole(ce));
                out.push(b);
                continue;
            }
        };
        let field = |i: usize| -> Result<String, String> {
            let f =
                fields.get(i).ok_or_else(|| format!("line {line}: the row has {} fields, the header {}", fields.len(), header.len()))?;
            if f.len() > MAX_FIELD {
                return Err(format!("line {line}: a field of {} bytes; accepted are at most {MAX_FIELD}", f.len()));
            }
            Ok(f.clone())
        };
        let short = |i: usize| field(i).map(|s| s.trim().to_string()).unwrap_or_default();
        let (student, exercise) = (short(cs), short(ce));
        let mut answer = field(cs).and(field(ce)).and(field(ca));
        if answer.is_ok() && student.is_empty() {
            answer = Err(format!("line {line}: the student name is empty; every row names its student"));
        }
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
                    Id::ALL.iter().filter(|e| !e.is_statement()).map(|e| e.name()).collect::<Vec<_>>().join(", ")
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
        // The message, the answer with a caret under the spot, and the allowed names: what
        // `surfbench exercise check` prints.
        Err(e) => ("invalid", e.to_string()),
    }
}

/// Grade every student's last submission of each exercise, in parallel; identical
/// (exercise, answer) pairs are checked once. An earlier submission of the same student and
/// exercise is superseded (the feedback says by which line), so resubmitting never adds to
/// a score. The result is in the order of the graded rows and the same for the same seed.
pub fn grade(subs: &[Submission], seed: u64) -> Vec<Grade> {
    // The last row of each (student, exercise); rows without a student stand alone.
    let mut last: std::collections::HashMap<(&str, &str), usize> = Default::default();
    let mut earlier: BTreeMap<usize, Vec<u64>> = BTreeMap::new();
    for (i, s) in subs.iter().enumerate() {
        if s.student.is_empty() {
            continue;
        }
        if let Some(prev) = last.insert((s.student.as_str(), s.exercise.as_str()), i) {
            let mut lines = earlier.remove(&prev).unwrap_or_default();
            lines.push(subs[prev].line);
            earlier.insert(i, lines);
        }
    }
    let graded: Vec<usize> = (0..subs.len())
        .filter(|&i| subs[i].student.is_empty() || last.get(&(subs[i].student.as_str(), subs[i].exercise.as_str())) == Some(&i))
        .collect();
    let mut unique: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    for &i in &graded {
        if let Ok(a) = &subs[i].answer {
            let n = unique.len();
            unique.entry((subs[i].exercise.as_str(), a.as_str())).or_insert(n);
        }
    }
    let keys: Vec<(&str, &str)> = unique.keys().copied().collect();
    let done: Vec<(&'static str, String)> = keys.par_iter().map(|(e, a)| grade_one(e, a, seed)).collect();
    let result: BTreeMap<(&str, &str), &(&'static str, String)> = keys.iter().copied().zip(done.iter()).collect();
    graded
        .into_iter()
        .map(|i| {
            let s = &subs[i];
            let (verdict, mut feedback) = match &s.answer {
                Ok(a) => result[&(s.exercise.as_str(), a.as_str())].clone(),
                Err(why) => ("invalid", why.clone()),
            };
            if let Some(lines) = earlier.get(&i) {
                let shown: Vec<String> = lines.iter().map(u64::to_string).collect();
                let note = format!(
                    "resubmitted: line {} is graded, line{} {} superseded",
                    s.line,
                    if lines.len() > 1 { "s" } else { "" },
                    shown.join(", ")
                );
                feedback = if feedback.is_empty() { note } else { format!("{note}; {feedback}") };
            }
            Grade {
                student: s.student.clone(),
                exercise: s.exercise.clone(),
                verdict,
                score: u8::from(verdict == "correct"),
                feedback,
                line: s.line,
            }
        })
        .collect()
}

/// The exercises of the assignment: every gradeable exercise some row of the file names, in
/// the lecture's order. Each student's `max_score` is their number, a skipped one scores 0.
pub fn assignment(grades: &[Grade]) -> Vec<Id> {
    let mut ids: Vec<Id> = grades.iter().filter_map(|g| Id::parse(&g.exercise)).filter(|id| !id.is_statement()).collect();
    ids.sort_by_key(|&i| i as usize);
    ids.dedup();
    ids
}

/// A CSV cell that a spreadsheet shows as text: a cell that begins with `=`, `+`, `-`, `@`,
/// a tab or a carriage return would be read as a formula (OWASP's CSV injection), so it
/// gets a leading `'`, which spreadsheets hide.
pub fn csv_cell(s: &str) -> String {
    if s.starts_with(['=', '+', '-', '@', '\t', '\r']) {
        format!("'{s}")
    } else {
        s.to_string()
    }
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
    let by_line: std::collections::HashMap<u64, &Submission> = subs.iter().map(|s| (s.line, s)).collect();
    let mut texts: BTreeMap<&str, usize> = BTreeMap::new();
    for g in grades {
        if g.exercise == exercise && g.verdict == "incorrect" {
            if let Some(Ok(a)) = by_line.get(&g.line).map(|s| &s.answer) {
                *texts.entry(a.as_str()).or_default() += 1;
            }
        }
    }
    let profiled: Vec<(&str, usize, Option<Profile>)> = texts.par_iter().map(|(t, n)| (*t, *n, profile(id, t, seed))).collect();
    // (profile, [(text, count)])
    type Group<'a> = (Option<Profile>, Vec<(&'a str, usize)>);
    // Each profile is bucketed by a hash of its rounded canonical form (hints::bucket), and
    // compared with `same` only within its bucket: near-linear, not quadratic, in the number
    // of distinct wrong answers.
    let mut groups: Vec<Group> = vec![];
    let mut buckets: std::collections::HashMap<super::hints::Bucket, Vec<usize>> = Default::default();
    for (t, n, p) in profiled {
        let Some(key) = p.as_ref().and_then(super::hints::bucket) else {
            groups.push((p, vec![(t, n)]));
            continue;
        };
        let bucket = buckets.entry(key).or_default();
        let found = bucket.iter().copied().find(|&g| match (&groups[g].0, &p) {
            (Some(q), Some(p)) => same(q, p),
            _ => false,
        });
        match found {
            Some(g) => groups[g].1.push((t, n)),
            None => {
                bucket.push(groups.len());
                groups.push((p, vec![(t, n)]));
            }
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
    let named = |n: usize, unnamed: usize| n - unnamed;
    let superseded = named(subs.len(), subs.iter().filter(|s| s.student.is_empty()).count())
        - named(grades.len(), grades.iter().filter(|g| g.student.is_empty()).count());
    let mut s = format!(
        "# Grades\n\n{}, {} graded ({} superseded by a later submission of the same student and exercise), {}, seed {seed}.\n\n",
        plural(subs.len(), "row"),
        grades.len(),
        superseded,
        plural(
            grades.iter().filter(|g| !g.student.is_empty()).map(|g| g.student.as_str()).collect::<std::collections::BTreeSet<_>>().len(),
            "student"
        )
    );
    let mut exercises: Vec<&str> =
        grades.iter().map(|g| g.exercise.as_str()).collect::<std::collections::BTreeSet<_>>().into_iter().collect();
    exercises.sort_by_key(|e| Id::parse(e).map_or(usize::MAX, |i| i as usize));
    for e in exercises {
        let mine: Vec<&Grade> = grades.iter().filter(|g| g.exercise == e).collect();
        let count = |v: &str| mine.iter().filter(|g| g.verdict == v).count();
        let shown = if e.is_empty() { "(none given)".to_string() } else { md_escape(e) };
        s += &format!(
            "## Exercise {shown}\n\n{}: {} correct, {} incorrect, {} invalid.\n\n",
            plural(mine.len(), "answer"),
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

/// `1 answer`, `2 answers`.
fn plural(n: usize, word: &str) -> String {
    format!("{n} {word}{}", if n == 1 { "" } else { "s" })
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

/// The Gradescope `results.json` of one student: a test per exercise of the assignment (a
/// skipped one scores 0 of 1), and one of `max_score` 0 per row naming no gradeable
/// exercise; `max_score` is the same for every student.
/// `execution_time`: seconds the whole class took to grade (Gradescope's field, whole seconds).
pub fn gradescope(rows: &[&Grade], assignment: &[Id], execution_time: u64) -> serde_json::Value {
    let test = |name: String, score: u8, max: u8, output: String| {
        serde_json::json!({
            "name": name,
            "score": score,
            "max_score": max,
            "status": if score == max && max > 0 { "passed" } else { "failed" },
            "output": output,
            "visibility": "visible",
        })
    };
    let said = |g: &Grade| format!("{}{}{}", g.verdict, if g.feedback.is_empty() { "" } else { ": " }, g.feedback);
    let mut tests = vec![];
    for id in assignment {
        match rows.iter().find(|g| Id::parse(&g.exercise) == Some(*id)) {
            Some(g) => tests.push(test(format!("exercise {}", g.exercise), g.score, 1, said(g))),
            None => tests.push(test(format!("exercise {}", id.name()), 0, 1, "no submission".into())),
        }
    }
    for g in rows.iter().filter(|g| !Id::parse(&g.exercise).is_some_and(|i| assignment.contains(&i))) {
        tests.push(test(format!("exercise {}", g.exercise), 0, 0, said(g)));
    }
    serde_json::json!({
        "score": rows.iter().filter(|g| Id::parse(&g.exercise).is_some_and(|i| assignment.contains(&i))).map(|g| g.score as u32).sum::<u32>(),
        "max_score": assignment.len(),
        "execution_time": execution_time,
        "visibility": "visible",
        "stdout_visibility": "visible",
        "tests": tests,
    })
}
