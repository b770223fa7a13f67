//! `surfbench serve`: a page where students check answers to the lecture's exercises, and
//! its JSON API (`POST /api/check`). Bound to localhost by default (a warning otherwise);
//! request bodies capped at 64 KiB (413 beyond, at once when the announced length is over);
//! connections bounded in time ([`guard`]); each check capped in time; at most a few checks
//! at once; answers only ever go through the checker's bounded expression language.

mod guard;

use axum::extract::{DefaultBodyLimit, State};
use axum::http::StatusCode;
use axum::response::{Html, IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use std::time::Duration;
use surfbench::exercise::{check, explanation, hints, Id, Verdict};

/// Largest request body.
pub const MAX_BODY: usize = 64 * 1024;
/// Longest a check may take.
pub const CHECK_TIME: Duration = Duration::from_secs(10);
/// Checks running at once (further requests wait for a slot, up to CHECK_TIME).
pub const CONCURRENT: usize = 4;

struct App {
    reveal: bool,
    slots: tokio::sync::Semaphore,
}

#[derive(Deserialize)]
struct CheckRequest {
    exercise: String,
    answer: Option<String>,
    #[serde(default)]
    seed: u64,
}

#[derive(Serialize, Default)]
struct CheckResponse {
    /// correct, incorrect, invalid, holds or fails.
    verdict: &'static str,
    feedback: String,
    counterexample: String,
    /// The reference answer: after a correct answer, or always with --reveal.
    #[serde(skip_serializing_if = "Option::is_none")]
    reference: Option<String>,
}

fn reference(id: &str) -> Option<String> {
    Id::parse(id).map(|id| explanation(id).reference)
}

fn judge(req: &CheckRequest, reveal: bool) -> CheckResponse {
    let mut r = match check(&req.exercise, req.answer.as_deref(), req.seed) {
        Ok(v) => {
            let hint = req
                .answer
                .as_deref()
                .zip(Id::parse(&req.exercise))
                .and_then(|(a, id)| hints::hint(id, a, &v, req.seed))
                .unwrap_or_default();
            match v {
                Verdict::Correct => CheckResponse { verdict: "correct", feedback: hint, ..Default::default() },
                Verdict::Incorrect { point, expected, got } => CheckResponse {
                    verdict: "incorrect",
                    feedback: hint,
                    counterexample: format!("at {point}: expected {expected}, got {got}"),
                    ..Default::default()
                },
                Verdict::Statement { holds, report } => {
                    CheckResponse { verdict: if holds { "holds" } else { "fails" }, feedback: report, ..Default::default() }
                }
            }
        }
        Err(e) => CheckResponse { verdict: "invalid", feedback: e.to_string(), ..Default::default() },
    };
    if reveal || r.verdict == "correct" {
        r.reference = reference(&req.exercise);
    }
    r
}

/// An error as the API's JSON (`verdict: invalid`, the reason in `feedback`) with its status.
fn api_error(status: StatusCode, feedback: String) -> Response {
    (status, Json(CheckResponse { verdict: "invalid", feedback, ..Default::default() })).into_response()
}

async fn api_check(State(app): State<Arc<App>>, req: Result<Json<CheckRequest>, axum::extract::rejection::JsonRejection>) -> Response {
    // A body that is not the request's JSON (400, 415, 422) is answered in JSON too.
    let req = match req {
        Ok(Json(r)) => r,
        Err(e) => return api_error(e.status(), e.body_text()),
    };
    if Id::parse(&req.exercise).is_none() {
        let known: Vec<&str> = Id::ALL.iter().map(|i| i.name()).collect();
        return api_error(StatusCode::NOT_FOUND, format!("unknown exercise `{}`; accepted: {}", req.exercise, known.join(", ")));
    }
    let busy = || {
        (
            StatusCode::SERVICE_UNAVAILABLE,
            Json(CheckResponse { verdict: "invalid", feedback: "the server is busy; try again".into(), ..Default::default() }),
        )
            .into_response()
    };
    let Ok(Ok(permit)) = tokio::time::timeout(CHECK_TIME, app.slots.acquire()).await else {
        return busy();
    };
    let reveal = app.reveal;
    let work = tokio::task::spawn_blocking(move || judge(&req, reveal));
    let r = tokio::time::timeout(CHECK_TIME, work).await;
    drop(permit);
    match r {
        Ok(Ok(resp)) => Json(resp).into_response(),
        Ok(Err(_)) => (
            StatusCode::INTERNAL_SERVER_ERROR,
            Json(CheckResponse { verdict: "invalid", feedback: "the check failed".into(), ..Default::default() }),
        )
            .into_response(),
        Err(_) => (
            StatusCode::SERVICE_UNAVAILABLE,
            Json(CheckResponse {
                verdict: "invalid",
                feedback: format!("the check took longer than {} s and was abandoned", CHECK_TIME.as_secs()),
                ..Default::default()
            }),
        )
            .into_response(),
    }
}

#[derive(Serialize)]
struct ExerciseInfo {
    id: &'static str,
    statement: &'static str,
    show_that: bool,
}

async fn exercises() -> Json<Vec<ExerciseInfo>> {
    Json(Id::ALL.iter().map(|i| ExerciseInfo { id: i.name(), statement: i.summary(), show_that: i.is_statement() }).collect())
}

async fn page() -> Html<&'static str> {
    Html(include_str!("serve.html"))
}

/// A request whose `Content-Length` is over [`MAX_BODY`] gets 413 before its body is read.
async fn announced_length(req: axum::extract::Request, next: axum::middleware::Next) -> Response {
    let announced = req.headers().get(axum::http::header::CONTENT_LENGTH).and_then(|v| v.to_str().ok()).and_then(|v| v.parse::<u64>().ok());
    if announced.is_some_and(|n| n > MAX_BODY as u64) {
        return (
            StatusCode::PAYLOAD_TOO_LARGE,
            Json(CheckResponse {
                verdict: "invalid",
                feedback: format!("the request body is over {MAX_BODY} bytes"),
                ..Default::default()
            }),
        )
            .into_response();
    }
    next.run(req).await
}

/// The router (also used by the tests through the binary).
fn router(reveal: bool) -> Router {
    let app = Arc::new(App { reveal, slots: tokio::sync::Semaphore::new(CONCURRENT) });
    Router::new()
        .route("/", get(page))
        .route("/api/exercises", get(exercises))
        .route("/api/check", post(api_check))
        .layer(DefaultBodyLimit::max(MAX_BODY))
        .layer(axum::middleware::from_fn(announced_length))
        .with_state(app)
}

/// Serve until killed; prints the address it listens on.
pub fn serve(bind: &str, port: u16, reveal: bool) -> u8 {
    let rt = match tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build() {
        Ok(r) => r,
        Err(e) => return super::usage(format!("cannot start the server: {e}")),
    };
    rt.block_on(async {
        let listener = match tokio::net::TcpListener::bind((bind, port)).await {
            Ok(l) => l,
            Err(e) => return super::usage(format!("--bind {bind} --port {port}: {e}")),
        };
        let addr = listener.local_addr().map(|a| a.to_string()).unwrap_or_default();
        if listener.local_addr().is_ok_and(|a| !a.ip().is_loopback()) {
            eprintln!(
                "warning: --bind {bind}: the checker is reachable from other machines on {addr}; it has no authentication (the default, 127.0.0.1, is this machine only)"
            );
        }
        super::outln(format!(
            "surfbench serve: http://{addr}/ (exercise page; POST /api/check){}",
            if reveal { "; references revealed" } else { "" }
        ));
        match axum::serve(guard::GuardedListener(listener), router(reveal)).await {
            Ok(()) => 0,
            Err(e) => super::usage(format!("server: {e}")),
        }
    })
}
