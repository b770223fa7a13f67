//! `surfbench compare`.

use std::path::Path;

pub fn compare(base: &Path, new: &Path, ef: f64, tf: f64) -> u8 {
    if !(ef >= 1.0 && tf >= 1.0) {
        eprintln!("error: --error-factor and --time-factor must be numbers ≥ 1");
        return 2;
    }
    let regs = match surfbench::analysis::compare::compare(base, new, ef, tf) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {e}");
            return 2;
        }
    };
    let md = surfbench::analysis::compare::markdown(base, new, &regs, ef, tf);
    let write = || -> anyhow::Result<()> {
        std::fs::write(new.join("compare.md"), &md)?;
        let mut w = csv::Writer::from_path(new.join("compare.csv"))?;
        w.write_record(["kind", "key", "base", "new"])?;
        for r in &regs {
            w.serialize(r)?;
        }
        w.flush()?;
        Ok(())
    };
    if let Err(e) = write() {
        eprintln!("error: writing into {}: {e}", new.display());
        return 2;
    }
    print!("{md}");
    if regs.is_empty() {
        0
    } else {
        1
    }
}
