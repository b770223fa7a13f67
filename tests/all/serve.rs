//! `surfbench serve` (issue #18): the JSON API over plain HTTP (verdicts, hints, the 413,
//! bad JSON) and the page in a real browser: headless Chromium driven over WebDriver
//! (chromedriver, W3C WebDriver over plain HTTP) types an answer, clicks, and reads the verdict.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};

/// A running server (or chromedriver), killed on drop.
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
    // Errors are JSON with their status: bad JSON 400, an unknown exercise 404.
    let (status, body) = post(&srv.addr, "/api/check", b"not json");
    assert_eq!(status, 400);
    let v: serde_json::Value = serde_json::from_str(&body).unwrap_or_else(|e| panic!("{e}: {body}"));
    assert_eq!(v["verdict"], "invalid");
    let (status, body) = post(&srv.addr, "/api/check", br#"{"exercise": "7", "answer": "1"}"#);
    assert_eq!(status, 404, "{body}");
    let v: serde_json::Value = serde_json::from_str(&body).unwrap_or_else(|e| panic!("{e}: {body}"));
    assert!(v["feedback"].as_str().unwrap().contains("unknown exercise `7`"), "{v}");
    let srv = start(&["--reveal"]);
    assert!(check(&srv.addr, "2", "cross(D(s), v)")["reference"].is_string(), "--reveal shows the reference");
}

#[test]
fn slow_and_oversized_clients_are_answered_at_once_or_cut_off() {
    use std::time::{Duration, Instant};
    let srv = start(&[]);
    // A body announced over the cap: 413 at once, before any of it is sent.
    let mut s = TcpStream::connect(&srv.addr).unwrap();
    s.set_read_timeout(Some(Duration::from_secs(5))).unwrap();
    let t0 = Instant::now();
    s.write_all(b"POST /api/check HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: 100000000\r\n\r\n").unwrap();
    let mut buf = [0u8; 64];
    let n = s.read(&mut buf).expect("an answer before the body");
    assert!(String::from_utf8_lossy(&buf[..n]).starts_with("HTTP/1.1 413"), "{}", String::from_utf8_lossy(&buf[..n]));
    assert!(t0.elapsed() < Duration::from_secs(3));
    // A header sent one byte at a time, and a body of one byte every 5 s: cut off, so a
    // connection cannot be held for good (the idle limit is 10 s, the lifetime 30 s).
    let mut slow = TcpStream::connect(&srv.addr).unwrap();
    slow.write_all(b"POST /api/check HTTP/1.1\r\nHost: x\r\nContent-Length: 1000\r\n\r\n{").unwrap();
    let t0 = Instant::now();
    let mut closed = false;
    while t0.elapsed() < Duration::from_secs(45) {
        std::thread::sleep(Duration::from_secs(5));
        if slow.write_all(b" ").is_err() {
            closed = true;
            break;
        }
    }
    assert!(closed, "a body sent at 1 byte per 5 s kept its connection for 45 s");
    assert!(t0.elapsed() < Duration::from_secs(42), "{:?}", t0.elapsed());
    // The server still answers.
    assert_eq!(check(&srv.addr, "2", "cross(dD(s), v)")["verdict"], "correct");
}

#[test]
fn a_bind_beyond_this_machine_is_warned_about() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_surfbench"))
        .args(["serve", "--port", "0", "--bind", "0.0.0.0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stderr.take().unwrap()).read_line(&mut line).unwrap();
    let _ = child.kill();
    let _ = child.wait();
    assert!(line.contains("warning: --bind 0.0.0.0") && line.contains("reachable from other machines"), "{line}");
}

/// One W3C WebDriver command to chromedriver on localhost (plain HTTP/1.1, `Connection:
/// close`): its `value`, or the driver's error. The protocol is a few JSON requests; the
/// browser and its driver are the real components under test, so no client crate (and its
/// 48 dependencies) is built for them.
fn webdriver(port: u16, method: &str, path: &str, body: serde_json::Value) -> Result<serde_json::Value, String> {
    let body = if method == "GET" || method == "DELETE" { String::new() } else { body.to_string() };
    let mut s = TcpStream::connect(("127.0.0.1", port)).map_err(|e| e.to_string())?;
    let head = format!(
        "{method} {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    s.write_all(head.as_bytes()).and_then(|_| s.write_all(body.as_bytes())).map_err(|e| e.to_string())?;
    // chromedriver answers `Connection: close` but keeps the socket open: read the head, then
    // exactly `Content-Length` bytes (or chunks to the last one); never more than 60 s.
    s.set_read_timeout(Some(std::time::Duration::from_secs(60))).map_err(|e| e.to_string())?;
    let mut raw = vec![];
    let mut buf = [0u8; 65536];
    let (headers, payload) = loop {
        let n = s.read(&mut buf).map_err(|e| format!("{method} {path}: {e}"))?;
        raw.extend_from_slice(&buf[..n]);
        let Some(end) = raw.windows(4).position(|w| w == b"\r\n\r\n") else {
            if n == 0 {
                return Err(format!("no HTTP response: {}", String::from_utf8_lossy(&raw)));
            }
            continue;
        };
        let head = String::from_utf8_lossy(&raw[..end]).to_ascii_lowercase();
        let body = &raw[end + 4..];
        let length = head.lines().find_map(|l| l.strip_prefix("content-length:")).and_then(|v| v.trim().parse::<usize>().ok());
        let chunked = head.lines().any(|l| l.starts_with("transfer-encoding:") && l.contains("chunked"));
        let done = match length {
            Some(len) => body.len() >= len,
            None => chunked && body.windows(5).any(|w| w == b"0\r\n\r\n"),
        };
        if done || n == 0 {
            let text = String::from_utf8_lossy(body).to_string();
            break (head, if chunked { unchunk(&text) } else { text });
        }
    };
    let v: serde_json::Value = serde_json::from_str(&payload).map_err(|e| format!("{e}: {payload}"))?;
    let status: u16 = headers.split_whitespace().nth(1).and_then(|c| c.parse().ok()).unwrap_or(0);
    if status != 200 {
        return Err(format!("{method} {path}: HTTP {status}: {}", v["value"]));
    }
    Ok(v["value"].clone())
}

/// The body of a chunked HTTP/1.1 response.
fn unchunk(mut s: &str) -> String {
    let mut out = String::new();
    while let Some((size, rest)) = s.split_once("\r\n") {
        let n = usize::from_str_radix(size.trim(), 16).unwrap_or(0);
        if n == 0 || rest.len() < n {
            break;
        }
        out.push_str(&rest[..n]);
        s = rest[n..].trim_start_matches("\r\n");
    }
    out
}

/// A WebDriver session in headless Chromium.
struct Browser {
    port: u16,
    session: String,
}

impl Browser {
    fn cmd(&self, method: &str, path: &str, body: serde_json::Value) -> serde_json::Value {
        let path = format!("/session/{}{path}", self.session);
        webdriver(self.port, method, &path, body).unwrap_or_else(|e| panic!("{e}"))
    }

    /// The element matching `css`, waited for up to 20 s (the page fetches the verdict).
    fn find(&self, css: &str) -> String {
        let deadline = std::time::Instant::now() + std::time::Duration::from_secs(20);
        loop {
            let path = format!("/session/{}/element", self.session);
            match webdriver(self.port, "POST", &path, serde_json::json!({"using": "css selector", "value": css})) {
                Ok(v) => return v["element-6066-11e4-a52e-4f735466cecf"].as_str().expect("a W3C element reference").to_string(),
                Err(e) if std::time::Instant::now() > deadline => panic!("no element `{css}`: {e}"),
                Err(_) => std::thread::sleep(std::time::Duration::from_millis(100)),
            }
        }
    }

    fn text(&self, element: &str) -> String {
        self.cmd("GET", &format!("/element/{element}/text"), serde_json::Value::Null).as_str().unwrap_or_default().to_string()
    }
}

/// chromedriver (killed on drop) and a headless Chromium session in it.
fn chromium() -> (Server, Browser) {
    let port = std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
    let driver = Command::new("chromedriver")
        .arg(format!("--port={port}"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("chromedriver (Debian chromium-driver, installed by .ci/deps)");
    let driver = Server { child: driver, addr: String::new() }; // killed on drop, a panic too
    let caps = serde_json::json!({"capabilities": {"alwaysMatch": {"goog:chromeOptions": {
        "args": ["--headless", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"], "binary": "/usr/bin/chromium"}}}});
    let mut session = None;
    for _ in 0..50 {
        if let Ok(v) = webdriver(port, "POST", "/session", caps.clone()) {
            session = v["sessionId"].as_str().map(str::to_string);
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
    }
    (driver, Browser { port, session: session.expect("a WebDriver session") })
}

#[test]
fn the_report_has_no_horizontal_overflow_at_400_and_1400_px() {
    // Issue #34: the page was 495 px wide in a 400 px frame (.pair>section had no min-width).
    let d = crate::common::tmpdir("report-layout");
    let case = crate::common::write_case(
        &d,
        "c.toml",
        "name='layout'\nsamples=2\nformulas=['2.1','3.1']\n[rays]\nrandom=20\n[[surface]]\nname='a-surface-with-a-rather-long-name-for-the-tables'\nkind='sphere'\nradius=1.0\n",
    );
    let out = d.join("out");
    assert_eq!(crate::common::run(&["run", &case, "--out", out.to_str().unwrap(), "--quiet"]).0, Some(0));
    let (_driver, b) = chromium();
    for width in [400, 1400] {
        b.cmd("POST", "/window/rect", serde_json::json!({"width": width, "height": 900}));
        b.cmd("POST", "/url", serde_json::json!({"url": format!("file://{}", out.join("index.html").display())}));
        let v = b.cmd(
            "POST",
            "/execute/sync",
            serde_json::json!({"script": "return [document.documentElement.scrollWidth, document.documentElement.clientWidth, document.querySelectorAll('td.num').length]", "args": []}),
        );
        let (scroll, client, num) = (v[0].as_u64().unwrap(), v[1].as_u64().unwrap(), v[2].as_u64().unwrap());
        assert!(client > 300 && scroll <= client, "at {width} px the page is {scroll} px wide in {client}");
        assert!(num > 10, "numeric cells are right-aligned (class num): {num}");
    }
    // The summary table sorts and filters (tables.js): type a method's name, and only its
    // rows stay; click the max-error header, and the shown rows are in ascending order.
    let sec = "#summary-per-case-formula-method-and-oracle";
    b.cmd(
        "POST",
        "/execute/sync",
        serde_json::json!({"script": format!("document.querySelector('{sec} details').open = true"), "args": []}),
    );
    let table = format!("document.querySelector('{sec} table.sortable')");
    let rows = |b: &Browser| -> (u64, u64) {
        let v = b.cmd(
            "POST",
            "/execute/sync",
            serde_json::json!({"script": format!("const t = {table}; const r = [...t.tBodies[0].rows]; return [r.length, r.filter(x => !x.hidden).length]"), "args": []}),
        );
        (v[0].as_u64().unwrap(), v[1].as_u64().unwrap())
    };
    let (all, shown) = rows(&b);
    assert!(all >= 8 && shown == all, "{all} rows, {shown} shown");
    let input = b.find(&format!("{sec} .tablebar input"));
    b.cmd("POST", &format!("/element/{input}/value"), serde_json::json!({"text": "quadratic-naive"}));
    let (_, kept) = rows(&b);
    assert!(kept > 0 && kept < all, "the filter kept {kept} of {all}");
    let order = b.cmd(
        "POST",
        "/execute/sync",
        serde_json::json!({"script": format!("const t = {table}; const j = [...t.tHead.rows[0].cells].findIndex(c => c.textContent.startsWith('max')); t.tHead.rows[0].cells[j].click(); return [t.tHead.rows[0].cells[j].getAttribute('aria-sort'), [...t.tBodies[0].rows].filter(x => !x.hidden).map(r => r.cells[j].textContent)]"), "args": []}),
    );
    assert_eq!(order[0], "ascending");
    let key = |s: &str| if s == "∞" { f64::INFINITY } else { s.parse::<f64>().unwrap_or(f64::NAN) };
    let vals: Vec<f64> = order[1].as_array().unwrap().iter().map(|x| key(x.as_str().unwrap())).collect();
    assert!(vals.len() as u64 == kept && vals.iter().all(|v| !v.is_nan()), "{order}");
    assert!(vals.windows(2).all(|w| w[0] <= w[1]), "not ascending: {vals:?}");
    let _ = webdriver(b.port, "DELETE", &format!("/session/{}", b.session), serde_json::Value::Null);
}

#[test]
fn a_student_checks_an_answer_in_headless_chromium() {
    let srv = start(&[]);
    let (_driver, b) = chromium();
    let port = b.port;

    b.cmd("POST", "/url", serde_json::json!({"url": format!("http://{}/", srv.addr)}));
    let verdict_of = |answer: &str| {
        let box_ = b.find("#answer-2");
        b.cmd("POST", &format!("/element/{box_}/clear"), serde_json::json!({}));
        b.cmd("POST", &format!("/element/{box_}/value"), serde_json::json!({"text": answer}));
        let button = b.find("#check-2");
        b.cmd("POST", &format!("/element/{button}/click"), serde_json::json!({}));
        let v = b.find("#result-2 .verdict");
        (b.text(&v), b.text(&b.find("#result-2")))
    };
    let (wv, wf) = verdict_of("cross(D(s), v)");
    let (rv, rf) = verdict_of("cross(dD(s), v)");
    // `code` in a statement or a feedback is rendered as code, not shown as backticks.
    let (_, iv) = verdict_of("cross(dD(s), w)");
    let shown = b.cmd(
        "POST",
        "/execute/sync",
        serde_json::json!({"script": "const p = document.querySelector('#ex-1a p'); const f = document.querySelector('#result-2 .feedback'); return [p.textContent.includes('`'), p.querySelectorAll('code').length, f.textContent.includes('`'), f.querySelectorAll('code').length]", "args": []}),
    );
    assert_eq!(shown, serde_json::json!([false, 1, false, 1]), "backticks on the page: {iv}");
    let _ = webdriver(port, "DELETE", &format!("/session/{}", b.session), serde_json::Value::Null);
    assert_eq!(wv, "incorrect", "{wf}");
    assert!(wf.contains("D in place of D′") && wf.contains("counterexample"), "{wf}");
    assert_eq!(rv, "correct", "{rf}");
    assert!(rf.contains("reference"), "{rf}");
}
