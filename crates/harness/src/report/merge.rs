//! Merging shard report folders into one, in the unsharded order. Every shard is checked
//! against its manifest, and the shards against each other: the same case set and seed,
//! shards 1..N of one N, each exactly once, covering every work item.

use crate::report::dir::{check_rows, read, read_run};
use crate::rows::{Results, WorkItem, WorkKind};
use std::path::PathBuf;

/// Verify the shards, then merge them. The check rows stream from the shards' checks.csv into
/// `spool` (a folder; None: memory), each shard read once in its own item order.
pub fn merge(dirs: &[PathBuf], spool: Option<&std::path::Path>) -> Result<Results, String> {
    let mut runs = vec![];
    for d in dirs {
        let r = read_run(d)?;
        runs.push((d, r));
    }
    let (first_dir, first) = (&runs[0].0, &runs[0].1.manifest);
    for (d, r) in &runs[1..] {
        let m = &r.manifest;
        if m.cases_hash != first.cases_hash {
            return Err(format!(
                "{} comes from another case set than {} (the cases differ); shards of one run share their cases",
                d.display(),
                first_dir.display()
            ));
        }
        if m.seed != first.seed {
            return Err(format!(
                "{} ran with seed {}, {} with seed {}; shards of one run share the seed",
                d.display(),
                m.seed,
                first_dir.display(),
                first.seed
            ));
        }
    }
    match first.shard {
        None if runs.len() == 1 => {}
        None => return Err(format!("{} is not a shard (it was not run with --shard K/N)", first_dir.display())),
        Some((_, n)) => {
            let mut seen: Vec<Option<&PathBuf>> = vec![None; n];
            for (d, r) in &runs {
                let Some((k, nk)) = r.manifest.shard else {
                    return Err(format!("{} is not a shard (it was not run with --shard K/N)", d.display()));
                };
                if nk != n {
                    return Err(format!("{} is shard {k}/{nk}, {} is of {n} shards", d.display(), first_dir.display()));
                }
                if let Some(prev) = seen[k - 1] {
                    return Err(format!("{} and {} are both shard {k}/{n}", prev.display(), d.display()));
                }
                seen[k - 1] = Some(d);
            }
            let missing: Vec<String> =
                seen.iter().enumerate().filter(|(_, s)| s.is_none()).map(|(k, _)| format!("{}/{n}", k + 1)).collect();
            if !missing.is_empty() {
                return Err(format!("shard {} is missing; give every shard of the run", missing.join(", ")));
            }
        }
    }
    let mut parts = vec![];
    let mut rows = vec![];
    for d in dirs {
        parts.push(read(d).map_err(|e| e.to_string())?);
        rows.push(check_rows(d).map_err(|e| e.to_string())?.peekable());
    }
    let mut items: Vec<(WorkItem, usize)> = vec![];
    for (p, r) in parts.iter().enumerate() {
        for it in &r.items {
            if items.iter().any(|(x, _)| x.index == it.index) {
                return Err(format!("work item {} ({}) appears in more than one shard", it.index, it.label()));
            }
            items.push((it.clone(), p));
        }
    }
    items.sort_by_key(|(it, _)| it.index);
    if first.shard.is_some() && (items.len() != first.items_total || items.iter().enumerate().any(|(i, (it, _))| it.index != i)) {
        return Err(format!("the shards hold {} of the run's {} work items", items.len(), first.items_total));
    }
    let mut out = Results {
        env: parts[0].env.clone(),
        cases: parts[0].cases.clone(),
        cases_hash: first.cases_hash.clone(),
        shard: None,
        items_total: first.items_total,
        ..Results::default()
    };
    if let Some(dir) = spool {
        out.checks = crate::rows::CheckTable::spooled(&dir.join("merged.csv"));
    }
    out.env.run_seconds = parts.iter().map(|p| p.env.run_seconds).fold(0.0, f64::max);
    out.env.peak_rss_mb = parts.iter().map(|p| p.env.peak_rss_mb).fold(0.0, f64::max);
    out.env.reference = crate::rows::env::ReferenceUse {
        exact_only: parts.iter().any(|p| p.env.reference.exact_only),
        filtered: parts.iter().map(|p| p.env.reference.filtered).sum(),
        exact: parts.iter().map(|p| p.env.reference.exact).sum(),
        filtered_ns: parts.iter().map(|p| p.env.reference.filtered_ns).sum(),
        exact_ns: parts.iter().map(|p| p.env.reference.exact_ns).sum(),
        undecided: parts.iter().fold(Default::default(), |a, p| p.env.reference.undecided.plus(&a)),
        // In work-item order, as one unsharded run writes them.
        by_source: {
            let mut rows: Vec<_> = parts.iter().flat_map(|p| p.env.reference.by_source.iter().cloned()).collect();
            let at = |r: &crate::rows::env::SourceUse| {
                items.iter().position(|(it, _)| it.case == r.case && it.subject().to_string() == r.surface).unwrap_or(usize::MAX)
            };
            rows.sort_by_key(|r| at(r));
            rows
        },
    };
    out.env.shard = (parts.len() > 1).then(|| format!("merged from {} shards", parts.len()));
    if parts.len() > 1 {
        // The merged run is a run of its own (its shards may be recorded too).
        out.env.run_id = crate::rows::env::new_run_id();
    }
    for r in &parts {
        for e in &r.expectations {
            if !out.expectations.contains(e) {
                out.expectations.push(e.clone());
            }
        }
    }
    for (it, p) in &items {
        let r = &parts[*p];
        let subject = it.subject();
        let (case, surface) = (it.case.as_str(), subject.to_string());
        out.plugin_output.extend(r.plugin_output.iter().filter(|o| o.item == it.label()).cloned());
        // A shard holds its items' rows item after item, in item order.
        while let Some((_, row)) = rows[*p].next_if(|(_, row)| row.as_ref().map_or(true, |c| c.case == case && c.subject == subject)) {
            out.checks.push(row?);
        }
        match &it.kind {
            WorkKind::Solvers => out.solvers.extend(r.solvers.iter().filter(|s| s.case == case).cloned()),
            WorkKind::Exercises => {}
            WorkKind::Surface { .. } => {
                out.images.extend(r.images.iter().filter(|i| i.case == case && i.surface == surface).cloned());
                out.embree.extend(r.embree.iter().filter(|e| e.case == case && e.surface == surface).cloned());
                out.timings.extend(r.timings.iter().filter(|t| t.case == case && t.surface.to_string() == surface).cloned());
            }
        }
        out.items.push(it.clone());
    }
    for (d, r) in dirs.iter().zip(rows.iter_mut()) {
        if let Some((line, row)) = r.next() {
            let what = row.map(|c| format!("{}/{}", c.case, c.subject)).unwrap_or_else(|e| e);
            return Err(format!("{}: line {line}: a row of {what} that is not where its work item's rows are (checks.csv is out of work-item order, or names an item the shard does not have)", d.join("checks.csv").display()));
        }
    }
    out.checks.finish();
    Ok(out)
}
