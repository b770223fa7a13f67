//! `surfbench tolerances`, `schema`, `completions` and `man`.

use super::outln;

pub fn tolerances() -> u8 {
    // Tab-separated, with a header (`cut -f`, `column -t -s$'\t'`).
    outln("name\tvalue\treason");
    for t in surfbench::tolerance::TABLE {
        outln(format!("{}\t{:e}\t{}", t.name, t.value, t.reason.split_whitespace().collect::<Vec<_>>().join(" ")));
    }
    0
}

/// `surfbench schema`: the JSON Schema of summary.json.
pub fn schema() -> u8 {
    super::out(&surfbench::report::json::schema());
    0
}

/// `surfbench completions SHELL`.
pub fn completions(shell: clap_complete::Shell, cmd: &mut clap::Command) -> u8 {
    let mut buf = Vec::new();
    clap_complete::generate(shell, cmd, "surfbench", &mut buf);
    super::out(&String::from_utf8_lossy(&buf));
    0
}

/// `surfbench man`: `surfbench.1` and `surfbench-<sub>[-<sub>].1` for every subcommand, into
/// `dir` (created when absent; only these files are written).
pub fn man(cmd: &clap::Command, dir: &std::path::Path) -> u8 {
    fn pages(cmd: &clap::Command, name: &str, dir: &std::path::Path, n: &mut usize) -> std::io::Result<()> {
        let page = cmd.clone().bin_name(name.replace('-', " "));
        let mut buf = Vec::new();
        clap_mangen::Man::new(page).title(name.to_uppercase()).render(&mut buf)?;
        std::fs::write(dir.join(format!("{name}.1")), buf)?;
        *n += 1;
        for sub in cmd.get_subcommands().filter(|s| s.get_name() != "help" && !s.is_hide_set()) {
            pages(sub, &format!("{name}-{}", sub.get_name()), dir, n)?;
        }
        Ok(())
    }
    if dir.exists() && !dir.is_dir() {
        return super::usage(format!("man -o {}: not a folder; accepted is a folder, created when absent", dir.display()));
    }
    let mut n = 0;
    let mut cmd = cmd.clone();
    cmd.build();
    if let Err(e) = std::fs::create_dir_all(dir).and_then(|_| pages(&cmd, "surfbench", dir, &mut n)) {
        return super::usage(format!("{}: {e}", dir.display()));
    }
    super::outln(format!("wrote {n} man pages into {}", dir.display()));
    0
}
