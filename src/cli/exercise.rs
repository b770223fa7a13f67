//! `surfbench exercise`.

pub fn exercise(id: &str, answer: Option<&str>, explain: bool, seed: u64) -> u8 {
    use surfbench::exercise::{check, explain as explain_text, Verdict, EXERCISES};
    if id == "list" {
        for (i, s) in EXERCISES {
            super::outln(format!("{i}\t{s}"));
        }
        return 0;
    }
    if explain {
        return match explain_text(id) {
            Some(t) => {
                super::outln(t.to_string());
                0
            }
            None => {
                eprintln!("error: unknown exercise `{id}`; accepted: {}", EXERCISES.iter().map(|e| e.0).collect::<Vec<_>>().join(", "));
                2
            }
        };
    }
    match check(id, answer, seed) {
        Ok(Verdict::Correct) => {
            super::outln("correct".to_string());
            0
        }
        Ok(Verdict::Incorrect { point, expected, got }) => {
            super::outln(format!("incorrect\ncounterexample: {point}\nexpected: {expected}\nstudent's value: {got}"));
            1
        }
        Ok(Verdict::Statement { holds, report }) => {
            super::outln(format!("{}\n{report}", if holds { "holds" } else { "fails" }));
            if holds {
                0
            } else {
                1
            }
        }
        Err(e) => {
            eprintln!("error: {}", super::safe(&e.to_string()));
            2
        }
    }
}

/// The marker of a grades folder: `--out` replaces only folders that have it (or are empty).
const MARKER: &str = ".surfbench-grades";

/// `surfbench exercise grade`.
pub fn grade(file: &std::path::Path, out: &std::path::Path, seed: u64) -> u8 {
    use surfbench::exercise::grade::{grade, gradescope, read, student_file, summary_md, GRADE_COLUMNS};
    if out.exists() {
        let ours = out.join(MARKER).exists();
        let empty = std::fs::read_dir(out).map(|mut d| d.next().is_none()).unwrap_or(false);
        if !out.is_dir() || !(ours || empty) {
            return super::usage(format!(
                "--out {}: exists and is not a grades folder (no {MARKER}); give a new or empty folder",
                out.display()
            ));
        }
    }
    let subs = match read(file) {
        Ok(s) => s,
        Err(e) => return super::usage(e),
    };
    let t0 = std::time::Instant::now();
    let grades = grade(&subs, seed);
    let tmp = out.with_file_name(format!(".tmp-{}-{}", out.file_name().and_then(|s| s.to_str()).unwrap_or("grades"), std::process::id()));
    let write = || -> std::io::Result<()> {
        std::fs::create_dir_all(tmp.join("gradescope"))?;
        std::fs::write(tmp.join(MARKER), "")?;
        let mut w = csv::Writer::from_path(tmp.join("grades.csv"))?;
        if grades.is_empty() {
            w.write_record(GRADE_COLUMNS)?;
        }
        for g in &grades {
            w.serialize(g)?;
        }
        w.flush()?;
        let mut by: std::collections::BTreeMap<String, Vec<&surfbench::exercise::grade::Grade>> = Default::default();
        for g in &grades {
            by.entry(g.student.clone()).or_default().push(g);
        }
        let mut used = std::collections::BTreeSet::new();
        for (student, rows) in &by {
            let mut name = student_file(student);
            let mut k = 2;
            while !used.insert(name.clone()) {
                name = format!("{}-{k}", student_file(student));
                k += 1;
            }
            std::fs::write(
                tmp.join("gradescope").join(format!("{name}.json")),
                serde_json::to_string_pretty(&gradescope(rows)).unwrap_or_default(),
            )?;
        }
        std::fs::write(tmp.join("summary.md"), summary_md(&subs, &grades, seed))?;
        if out.exists() {
            std::fs::remove_dir_all(out)?;
        }
        std::fs::rename(&tmp, out)
    };
    if let Err(e) = write() {
        let _ = std::fs::remove_dir_all(&tmp);
        return super::usage(format!("writing {}: {e}", out.display()));
    }
    let count = |v: &str| grades.iter().filter(|g| g.verdict == v).count();
    super::outln(format!(
        "graded {} rows in {:.1} s: {} correct, {} incorrect, {} invalid; {}/grades.csv, {}/summary.md, {}/gradescope/",
        grades.len(),
        t0.elapsed().as_secs_f64(),
        count("correct"),
        count("incorrect"),
        count("invalid"),
        out.display(),
        out.display(),
        out.display()
    ));
    0
}
