//! The ray classes (`[rays] classes`): per case, class and method, how many rays were
//! traced and how many failed (a failed `t-rel`, `misclassified` or `contract` row), from
//! the group digests (the class rows are not kept whole).

use crate::rows::{CheckTable, Metric};
use crate::spec::names::{RayClass, Sweep};

/// One row of the report's class table.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassRow {
    /// The case.
    pub case: String,
    /// The ray class.
    pub class: RayClass,
    /// The ray method.
    pub method: String,
    /// Rays traced (over the case's surfaces).
    pub rays: usize,
    /// Failing rows of the rays: the larger of the failed `t-rel` and `misclassified` rows
    /// (each ray has one of each), plus failed `contract` rows.
    pub failed: usize,
}

/// The class table, in first-appearance order.
pub fn rows(checks: &CheckTable) -> Vec<ClassRow> {
    let mut out: Vec<ClassRow> = vec![];
    // (case, class, method) → (t-rel n, t-rel fail, misclassified fail, contract fail)
    let mut acc: Vec<(usize, usize, usize, usize)> = vec![];
    for g in checks.groups() {
        let Some(Sweep::Class(class)) = g.sweep else {
            continue;
        };
        let method = g.method.to_string();
        let i = match out.iter().position(|r| r.case == g.case && r.class == class && r.method == method) {
            Some(i) => i,
            None => {
                out.push(ClassRow { case: g.case.clone(), class, method, rays: 0, failed: 0 });
                acc.push((0, 0, 0, 0));
                out.len() - 1
            }
        };
        match g.metric {
            Metric::TRel => {
                acc[i].0 += g.n;
                acc[i].1 += g.fail;
            }
            Metric::Misclassified => acc[i].2 += g.fail,
            Metric::Contract => acc[i].3 += g.fail,
            _ => {}
        }
    }
    for (r, a) in out.iter_mut().zip(acc) {
        r.rays = a.0;
        r.failed = a.1.max(a.2) + a.3;
    }
    out
}
