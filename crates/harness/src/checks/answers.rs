//! A case's sample answers through the exercise checker: one row each (formula `ex-<id>`,
//! metric `verdict`), passing when the checker gives the declared verdict.

use crate::checks::ctx::{CheckCtx, Measured};
use crate::exercise::{check_id, verdict_word, Verdict};
use crate::rows::{Input, Label, MethodId, Metric, Oracle, Value};
use crate::spec::AnswerSpec;

pub(crate) fn answer_checks(ctx: &mut CheckCtx, answers: &[AnswerSpec]) {
    for (k, a) in answers.iter().enumerate() {
        let r = check_id(a.exercise, a.answer.as_deref(), ctx.seed);
        let got = verdict_word(&r);
        let detail = match &r {
            Ok(Verdict::Incorrect { point, expected, got }) => format!(" at {point}: expected {expected}, got {got}"),
            Err(e) => format!(": {}", e.msg),
            _ => String::new(),
        };
        ctx.push(Measured {
            label: Label::Exercise(a.exercise),
            method: MethodId::Answer(k + 1),
            oracle: Oracle::Reference,
            sample: k,
            metric: Metric::Verdict,
            error: if got == a.expect { 0.0 } else { 1.0 },
            tolerance: 0.0,
            value: Value::Text(format!("{got}{detail}")),
            reference: Value::text(a.expect.name()),
            sweep: None,
            input: match &a.answer {
                Some(t) => Input::Text(t.clone()),
                None => Input::None,
            },
        });
    }
}
