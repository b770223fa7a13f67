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
                super::outln(format!("{t}"));
                0
            }
            None => {
                eprintln!(
                    "error: unknown exercise `{id}`; accepted: {}",
                    EXERCISES.iter().map(|e| e.0).collect::<Vec<_>>().join(", ")
                );
                2
            }
        };
    }
    match check(id, answer, seed) {
        Ok(Verdict::Correct) => {
            super::outln(format!("correct"));
            0
        }
        Ok(Verdict::Incorrect {
            point,
            expected,
            got,
        }) => {
            super::outln(format!(
                "incorrect\ncounterexample: {point}\nexpected: {expected}\nstudent's value: {got}"
            ));
            1
        }
        Ok(Verdict::Statement { holds, report }) => {
            super::outln(format!("{}\n{report}", if holds { "holds" } else { "fails" }));
            if holds { 0 } else { 1 }
        }
        Err(e) => {
            eprintln!("error: {}", super::safe(&e.to_string()));
            2
        }
    }
}
