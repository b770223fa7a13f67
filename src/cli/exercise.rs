//! `surfbench exercise`.

pub fn exercise(id: &str, answer: Option<&str>, explain: bool, seed: u64) -> u8 {
    use surfbench::exercise::{check, explain as explain_text, Id, Verdict};
    if id == "list" {
        for i in Id::ALL {
            super::outln(format!("{i}\t{}", i.summary()));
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
                eprintln!("error: unknown exercise `{id}`; accepted: {}", Id::accepted());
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

/// `surfbench exercise grade`: the grades folder has the discipline of `run --out`
/// ([`surfbench::report::OutDir`]): refused when it holds the submissions file or is
/// someone else's, built in a hidden sibling, swapped in whole, and what a killed run left
/// is recovered by the next.
pub fn grade(file: &std::path::Path, out: &std::path::Path, seed: u64) -> u8 {
    use surfbench::exercise::grade::{grade, read, summary_md};
    use surfbench::report::{FolderKind, OutDir};
    let dir = match OutDir::claim_kind(out, &[file.to_path_buf()], FolderKind::Grades) {
        Ok(d) => d,
        Err(e) => return super::usage(e),
    };
    let subs = match read(file) {
        Ok(s) => s,
        Err(e) => {
            dir.abandon(None);
            return super::usage(e);
        }
    };
    let t0 = std::time::Instant::now();
    let grades = grade(&subs, seed);
    let write = || -> Result<(), String> {
        let tmp = dir.temp()?;
        let io = |e: std::io::Error| format!("{}: {e}", tmp.display());
        write_grades(&tmp, &grades, t0.elapsed().as_secs()).map_err(io)?;
        std::fs::write(tmp.join("summary.md"), summary_md(&subs, &grades, seed)).map_err(io)?;
        dir.replace(&tmp)
    };
    if let Err(e) = write() {
        dir.abandon(dir.temp().ok().as_deref());
        return super::usage(format!("writing {}: {e}", out.display()));
    }
    let count = |v: &str| grades.iter().filter(|g| g.verdict == v).count();
    super::outln(format!(
        "graded {} rows ({} read) in {:.1} s: {} correct, {} incorrect, {} invalid; {}/grades.csv, {}/summary.md, {}/gradescope/",
        grades.len(),
        subs.len(),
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

/// `grades.csv` and `gradescope/` into the folder `tmp`.
fn write_grades(tmp: &std::path::Path, grades: &[surfbench::exercise::grade::Grade], seconds: u64) -> std::io::Result<()> {
    use surfbench::exercise::grade::{assignment, csv_cell, gradescope, student_file, GRADE_COLUMNS};
    let exercises = assignment(grades);
    std::fs::create_dir_all(tmp.join("gradescope"))?;
    let mut w = csv::Writer::from_path(tmp.join("grades.csv"))?;
    w.write_record(GRADE_COLUMNS)?;
    for g in grades {
        w.write_record([csv_cell(&g.student), csv_cell(&g.exercise), g.verdict.to_string(), g.score.to_string(), csv_cell(&g.feedback)])?;
    }
    w.flush()?;
    let mut by: std::collections::BTreeMap<&str, Vec<&surfbench::exercise::grade::Grade>> = Default::default();
    // A row that names no student is in grades.csv only.
    for g in grades.iter().filter(|g| !g.student.is_empty()) {
        by.entry(g.student.as_str()).or_default().push(g);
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
            serde_json::to_string_pretty(&gradescope(rows, &exercises, seconds)).unwrap_or_default(),
        )?;
    }
    Ok(())
}
