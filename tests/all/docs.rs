//! The docs stay true to the code: `cases/README.md` names every entry of every name list
//! the parser accepts, and `surfbench run --help` names every file a report holds.

use crate::common;
use surfbench::geom::shape::Kind;
use surfbench::spec::names::{ClusterSweep, RaySweep, SolverFamily, SweepTarget, VaryKind};
use surfbench::Formula;

fn missing(doc: &str, names: impl IntoIterator<Item = String>) -> Vec<String> {
    names.into_iter().filter(|n| !doc.contains(&format!("`{n}`"))).collect()
}

#[test]
fn cases_readme_names_every_accepted_name() {
    let doc = std::fs::read_to_string(common::repo("cases/README.md")).unwrap();
    let mut all: Vec<String> = vec![];
    all.extend(Kind::ALL.iter().map(|k| k.name().to_string()));
    all.extend(Formula::case_labels().iter().map(|s| s.to_string()));
    all.extend(SolverFamily::ALL.iter().map(|x| x.name().to_string()));
    all.extend(ClusterSweep::ALL.iter().map(|x| x.name().to_string()));
    all.extend(RaySweep::ALL.iter().map(|x| x.name().to_string()));
    all.extend(SweepTarget::ALL.iter().map(|x| x.name().to_string()));
    all.extend(VaryKind::ALL.iter().map(|x| x.name().to_string()));
    all.extend(surfbench::spec::schema::COMMON_KEYS.iter().map(|s| s.to_string()));
    all.extend(surfbench::spec::schema::HUNT_KEYS.iter().map(|s| s.to_string()));
    let m = missing(&doc, all);
    assert!(m.is_empty(), "cases/README.md does not mention: {m:?}");
}

#[test]
fn run_help_names_every_report_file() {
    let d = common::tmpdir("docs");
    let case = common::write_case(
        &d,
        "c.toml",
        "name='c'\nsamples=1\nformulas=['2.1']\nmethods=['autodiff']\n[[surface]]\nname='s'\nkind='sphere'\nradius=1.0\n",
    );
    let out = d.join("o");
    let o = common::run_quiet(&["run", &case, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(0));
    let (_, help, _) = common::run(&["run", "--help"]);
    for e in std::fs::read_dir(&out).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        let shown = if name.ends_with('/') || out.join(&name).is_dir() { format!("{name}/") } else { name };
        assert!(help.contains(&shown), "`run --help` does not name {shown}");
    }
}
