//! `surfbench serve` (issue #18): the JSON API over plain HTTP (verdicts, hints, the 413,
//! bad JSON) and the page in a real browser: headless Chromium driven over WebDriver
//! (chromedriver, the fantoccini crate) types an answer, clicks, and reads the verdict.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

/// A running server, killed on drop.
struct Server {
    child: Child,
    addr: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn start(extra: &[&str]) -> Server {
    let mut child = Command::new(env!("CARGO_BIN_EXE_surfbench"))
        .args(["serve", "--port", "0"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let addr =
        line.split("http://").nth(1).and_then(|s| s.split('/').next()).unwrap_or_else(|| panic!("no address in `{line}`")).to_string();
    assert!(addr.starts_with("127.0.0.1:"), "binds to localhost by default: {addr}");
    Server { child, addr }
}

/// POST a body; (status, response body).
fn post(addr: &str, path: &str, body: &[u8]) -> (u16, String) {
    let mut s = TcpStream::connect(addr).unwrap();
    let head = format!(
        "POST {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    s.write_all(head.as_bytes()).unwrap();
    let _ = s.write_all(body);
    let mut out = String::new();
    let _ = s.read_to_string(&mut out);
    let status = out.split_whitespace().nth(1).and_then(|c| c.parse().ok()).unwrap_or(0);
    (status, out.split("\r\n\r\n").nth(1).unwrap_or("").to_string())
}

fn check(addr: &str, exercise: &str, answer: &str) -> serde_json::Value {
    let body = serde_json::json!({"exercise": exercise, "answer": answer, "seed": 0}).to_string();
    let (status, text) = post(addr, "/api/check", body.as_bytes());
    assert_eq!(status, 200, "{text}");
    serde_json::from_str(&text).unwrap()
}

#[test]
fn the_api_judges_hints_and_refuses_what_it_must() {
    let srv = start(&[]);
    let r = check(&srv.addr, "2", "cross(dD(s), v)");
    assert_eq!(r["verdict"], "correct");
    assert!(r["reference"].as_str().unwrap().contains("cross(dD(s), v)"), "the reference after a correct answer");
    let r = check(&srv.addr, "2", "cross(D(s), v)");
    assert_eq!(r["verdict"], "incorrect");
    assert!(r["feedback"].as_str().unwrap().contains("D in place of D′"));
    assert!(!r["counterexample"].as_str().unwrap().is_empty());
    assert!(r.get("reference").is_none(), "no reference after a wrong answer without --reveal");
    let r = check(&srv.addr, "2", "cross(dD(s), w)");
    assert_eq!(r["verdict"], "invalid");
    assert!(r["feedback"].as_str().unwrap().contains("unknown name `w`"));
    let r = check(&srv.addr, "2", "system('rm -rf /')");
    assert_eq!(r["verdict"], "invalid", "only the expression language is evaluated");
    // 64 KiB is the cap: larger bodies get 413.
    let big = serde_json::json!({"exercise": "2", "answer": "x".repeat(70 * 1024)}).to_string();
    assert_eq!(post(&srv.addr, "/api/check", big.as_bytes()).0, 413);
    assert_eq!(post(&srv.addr, "/api/check", b"not json").0, 400);
    let srv = start(&["--reveal"]);
    assert!(check(&srv.addr, "2", "cross(D(s), v)")["reference"].is_string(), "--reveal shows the reference");
}

#[test]
fn a_student_checks_an_answer_in_headless_chromium() {
    let srv = start(&[]);
    let port = std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
    let mut driver = Command::new("chromedriver")
        .arg(format!("--port={port}"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromedriver (Debian chromium-driver, installed by .ci/deps)");
    let rt = tokio::runtime::Runtime::new().unwrap();
    let result = rt.block_on(async {
        let mut caps = serde_json::Map::new();
        caps.insert(
            "goog:chromeOptions".into(),
            serde_json::json!({"args": ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"], "binary": "/usr/bin/chromium"}),
        );
        let url = format!("http://127.0.0.1:{port}");
        let mut client = None;
        for _ in 0..50 {
            // Plain HTTP to chromedriver on localhost: no TLS connector needed.
            let http = hyper_util::client::legacy::connect::HttpConnector::new();
            if let Ok(c) = fantoccini::ClientBuilder::new(http).capabilities(caps.clone()).connect(&url).await {
                client = Some(c);
                break;
            }
            tokio::time::sleep(std::time::Duration::from_millis(200)).await;
        }
        let c = client.expect("a WebDriver session");
        c.goto(&format!("http://{}/", srv.addr)).await.unwrap();
        let verdict_of = |answer: &'static str| {
            let c = c.clone();
            async move {
                let box_ = c.wait().for_element(fantoccini::Locator::Id("answer-2")).await.unwrap();
                box_.clear().await.unwrap();
                box_.send_keys(answer).await.unwrap();
                c.find(fantoccini::Locator::Id("check-2")).await.unwrap().click().await.unwrap();
                let v = c.wait().for_element(fantoccini::Locator::Css("#result-2 .verdict")).await.unwrap();
                let fb = c.find(fantoccini::Locator::Id("result-2")).await.unwrap().text().await.unwrap();
                (v.text().await.unwrap(), fb)
            }
        };
        let wrong = verdict_of("cross(D(s), v)").await;
        let right = verdict_of("cross(dD(s), v)").await;
        c.close().await.unwrap();
        (wrong, right)
    });
    let _ = driver.kill();
    let _ = driver.wait();
    let ((wv, wf), (rv, rf)) = result;
    assert_eq!(wv, "incorrect", "{wf}");
    assert!(wf.contains("D in place of D′") && wf.contains("counterexample"), "{wf}");
    assert_eq!(rv, "correct", "{rf}");
    assert!(rf.contains("reference"), "{rf}");
}
