//! The search of one work item: a population of rays, seeded from the case's explicit rays
//! and rays of every class, each step a mutated copy of a tournament winner; a stall
//! restarts half the population from fresh class rays, keeping the best.

use super::moves::mutate;
use super::{Evaluator, RayInput, Score};
use crate::geom::surface::Model;
use crate::inputs::classes::class_ray;
use crate::spec::names::RayClass;
use rand::Rng;

/// Rays kept.
const POPULATION: usize = 24;
/// Rays of each class among the seeds.
const SEEDS_PER_CLASS: usize = 6;
/// Evaluations without a better best before a restart.
const STALL: usize = 2_500;

/// What a search found.
pub struct Found {
    /// The worst input found.
    pub best: Option<RayInput>,
    /// Its score.
    pub score: Option<Score>,
    /// Evaluations made.
    pub evals: usize,
    /// (evaluation, best ratio so far) at each improvement.
    pub trace: Vec<(usize, f64)>,
}

/// Fresh rays of every class (and `outside` where a class cannot be drawn).
fn class_rays(m: &Model, range: (f64, f64), n: usize, rng: &mut impl Rng) -> Vec<RayInput> {
    let mut out = vec![];
    for _ in 0..n {
        for c in RayClass::ALL {
            if let Some(r) = class_ray(c, m, rng, range).or_else(|| class_ray(RayClass::Outside, m, rng, range)) {
                out.push(RayInput::of(&r));
            }
        }
    }
    out
}

/// Search for the ray of worst score within `budget`, each evaluation costing `cost` of it
/// ([`super::evaluation_cost`] of the surface's degree).
pub fn search(
    ev: &Evaluator,
    m: &Model,
    explicit: &[RayInput],
    range: (f64, f64),
    budget: usize,
    cost: usize,
    rng: &mut impl Rng,
) -> Found {
    let mut pop: Vec<(RayInput, Score)> = vec![];
    let mut evals = 0;
    let mut trace = vec![];
    let mut best: Option<(RayInput, Score)> = None;
    let mut since_best = 0;
    let mut spent = 0;
    let mut consider = |r: RayInput,
                        pop: &mut Vec<(RayInput, Score)>,
                        evals: &mut usize,
                        spent: &mut usize,
                        best: &mut Option<(RayInput, Score)>|
     -> bool {
        *evals += 1;
        *spent += cost;
        let Some(s) = ev.score(&r) else { return false };
        let better = best.as_ref().is_none_or(|(_, b)| s.ratio > b.ratio);
        if better {
            *best = Some((r, s));
            trace.push((*evals, s.ratio));
        }
        if pop.iter().any(|(x, _)| *x == r) {
            return better;
        }
        if pop.len() < POPULATION {
            pop.push((r, s));
        } else if let Some(w) = (0..pop.len()).min_by(|&a, &b| pop[a].1.ratio.total_cmp(&pop[b].1.ratio)) {
            if s.ratio >= pop[w].1.ratio {
                pop[w] = (r, s);
            }
        }
        better
    };
    let seeds: Vec<RayInput> = explicit.iter().copied().chain(class_rays(m, range, SEEDS_PER_CLASS, rng)).collect();
    for r in seeds {
        if spent >= budget {
            break;
        }
        consider(r, &mut pop, &mut evals, &mut spent, &mut best);
    }
    while spent < budget && !pop.is_empty() {
        // A tournament of three: the worst-scoring ray of three drawn is the parent.
        let parent = (0..3).map(|_| &pop[rng.gen_range(0..pop.len())]).max_by(|a, b| a.1.ratio.total_cmp(&b.1.ratio)).map(|p| p.0);
        let Some(parent) = parent else { break };
        let child = mutate(&parent, m, ev, rng);
        if consider(child, &mut pop, &mut evals, &mut spent, &mut best) {
            since_best = 0;
        } else {
            since_best += 1;
        }
        if since_best >= STALL {
            // Restart: keep the better half, refill from fresh class rays and the best.
            since_best = 0;
            pop.sort_by(|a, b| b.1.ratio.total_cmp(&a.1.ratio));
            pop.truncate(POPULATION / 2);
            for r in class_rays(m, range, 1, rng) {
                if spent >= budget {
                    break;
                }
                consider(r, &mut pop, &mut evals, &mut spent, &mut best);
            }
        }
    }
    if let Some((_, s)) = &best {
        trace.push((evals, s.ratio));
    }
    Found { best: best.map(|b| b.0), score: best.map(|b| b.1), evals, trace }
}
