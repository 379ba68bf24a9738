//! Cross-entropy method over a box of plan parameters: sample a population from a
//! Gaussian, keep the cheapest candidates (elites), refit the Gaussian to them, repeat.
//! Samples come from a ChaCha8 generator seeded by the caller, and rollouts return in
//! plan order, so the plan is a function of the seed (serial or parallel alike).

use super::rollout::{Outcome, Plan, Rollouts};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;

/// What the planner optimises.
pub trait Problem {
    /// Lower and upper bound of every parameter.
    fn bounds(&self) -> Vec<(f64, f64)>;
    /// The plan a parameter vector stands for.
    fn plan(&self, params: &[f64]) -> Plan;
    /// Cost of a rollout's outcome (lower is better).
    fn cost(&self, outcome: &Outcome) -> f64;
}

/// Budget and search widths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CemSettings {
    /// Candidates per iteration (≥ 1).
    pub population: usize,
    /// Candidates kept to refit the distribution (1 ..= population).
    pub elites: usize,
    /// Iterations.
    pub iterations: usize,
    /// Initial standard deviation, as a fraction of each parameter's range.
    pub initial_std: f64,
    /// Floor of the standard deviation, as a fraction of each parameter's range.
    pub min_std: f64,
    /// Seed of the sampler.
    pub seed: u64,
}

/// The state after one iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct Iteration {
    /// 0-based.
    pub index: usize,
    /// Cheapest cost found so far.
    pub best_cost: f64,
    /// Mean cost of this iteration's elites.
    pub elite_cost: f64,
    /// Rollouts of this iteration that failed (an error; their cost is +∞).
    pub failed: usize,
    /// Why the first of them failed (a divergence, a refused command, a lost server).
    pub first_failure: Option<String>,
    /// Distribution mean after refitting.
    pub mean: Vec<f64>,
    /// Distribution standard deviation after refitting.
    pub std: Vec<f64>,
}

/// The plan found.
#[derive(Debug, Clone, PartialEq)]
pub struct CemResult {
    /// Parameters of the cheapest rollout.
    pub params: Vec<f64>,
    /// Its cost.
    pub cost: f64,
    /// Every iteration.
    pub iterations: Vec<Iteration>,
    /// Rollouts run.
    pub rollouts: usize,
}

/// Search `problem` from the saved state `from`, calling `progress` after each iteration.
/// Panics on settings out of their documented ranges (naming the field and the range).
pub fn optimise<R: Rollouts, P: Problem>(
    rollouts: &mut R,
    from: &R::Snapshot,
    problem: &P,
    settings: &CemSettings,
    mut progress: impl FnMut(&Iteration),
) -> CemResult {
    assert!(
        settings.population >= 1,
        "CemSettings.population = 0: CEM needs at least one candidate"
    );
    assert!(
        (1..=settings.population).contains(&settings.elites),
        "CemSettings.elites = {}: must be in [1, population = {}]",
        settings.elites,
        settings.population
    );
    let bounds = problem.bounds();
    let width: Vec<f64> = bounds.iter().map(|(lo, hi)| hi - lo).collect();
    let mut mean: Vec<f64> = bounds.iter().map(|(lo, hi)| 0.5 * (lo + hi)).collect();
    let mut std: Vec<f64> = width.iter().map(|w| settings.initial_std * w).collect();
    let elites = settings.elites;
    let mut rng = ChaCha8Rng::seed_from_u64(settings.seed);
    let mut best: Option<(Vec<f64>, f64)> = None;
    let mut iterations = Vec::with_capacity(settings.iterations);
    for index in 0..settings.iterations {
        let candidates: Vec<Vec<f64>> = (0..settings.population)
            .map(|_| {
                bounds
                    .iter()
                    .enumerate()
                    .map(|(k, (lo, hi))| {
                        let z: f64 = rng.sample(StandardNormal);
                        (mean[k] + std[k] * z).clamp(*lo, *hi)
                    })
                    .collect()
            })
            .collect();
        let plans: Vec<Plan> = candidates.iter().map(|c| problem.plan(c)).collect();
        let results = rollouts.rollouts(from, &plans);
        let costs: Vec<f64> = results
            .iter()
            .map(|r| r.as_ref().map_or(f64::INFINITY, |o| problem.cost(o)))
            .collect();
        let first_failure = results
            .iter()
            .find_map(|r| r.as_ref().err())
            .map(ToString::to_string);
        let mut order: Vec<usize> = (0..candidates.len()).collect();
        order.sort_by(|&a, &b| costs[a].total_cmp(&costs[b]));
        let elite = &order[..elites.min(order.len())];
        if let Some(&first) = elite.first()
            && best.as_ref().is_none_or(|(_, c)| costs[first] < *c)
        {
            best = Some((candidates[first].clone(), costs[first]));
        }
        for k in 0..bounds.len() {
            let n = elite.len() as f64;
            let m = elite.iter().map(|&i| candidates[i][k]).sum::<f64>() / n;
            let var = elite
                .iter()
                .map(|&i| (candidates[i][k] - m).powi(2))
                .sum::<f64>()
                / n;
            mean[k] = m;
            std[k] = var.sqrt().max(settings.min_std * width[k]);
        }
        let iteration = Iteration {
            index,
            best_cost: best.as_ref().map_or(f64::INFINITY, |(_, c)| *c),
            elite_cost: elite.iter().map(|&i| costs[i]).sum::<f64>() / elite.len() as f64,
            failed: results.iter().filter(|r| r.is_err()).count(),
            first_failure,
            mean: mean.clone(),
            std: std.clone(),
        };
        progress(&iteration);
        iterations.push(iteration);
    }
    let (params, cost) = best.unwrap_or((mean, f64::INFINITY));
    CemResult {
        params,
        cost,
        iterations,
        rollouts: settings.iterations * settings.population,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::rollout::Segment;
    use crate::sim::lockstep::Advance;

    /// A rollout that fails when its plan runs longer than 0.5 s.
    #[derive(Debug)]
    struct TooLong(f64);

    impl std::fmt::Display for TooLong {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "{} s is too long", self.0)
        }
    }

    impl std::error::Error for TooLong {}

    struct Mock;

    impl Rollouts for Mock {
        type Snapshot = ();
        type Error = TooLong;

        fn rollouts(&mut self, _: &(), plans: &[Plan]) -> Vec<Result<Outcome, TooLong>> {
            plans
                .iter()
                .map(|plan| match plan[0].advance {
                    Advance::Duration(d) if d > 0.5 => Err(TooLong(d)),
                    _ => Ok(Vec::new()),
                })
                .collect()
        }
    }

    /// One parameter in [0, 1]: the plan's duration.
    struct Duration;

    impl Problem for Duration {
        fn bounds(&self) -> Vec<(f64, f64)> {
            vec![(0.0, 1.0)]
        }
        fn plan(&self, params: &[f64]) -> Plan {
            vec![Segment {
                commands: Vec::new(),
                advance: Advance::Duration(params[0]),
            }]
        }
        fn cost(&self, _: &Outcome) -> f64 {
            0.0
        }
    }

    #[test]
    fn an_iteration_counts_its_failed_rollouts_and_says_why_the_first_failed() {
        let settings = CemSettings {
            population: 16,
            elites: 4,
            iterations: 1,
            initial_std: 0.5,
            min_std: 0.01,
            seed: 7,
        };
        let result = optimise(&mut Mock, &(), &Duration, &settings, |_| {});
        let it = &result.iterations[0];
        // Half the range fails; 16 draws around the middle fail about half the time.
        assert!(it.failed > 0 && it.failed < 16, "{it:?}");
        let why = it.first_failure.as_deref().unwrap();
        assert!(why.ends_with(" s is too long"), "{why}");
        let d: f64 = why.split(' ').next().unwrap().parse().unwrap();
        assert!(d > 0.5, "{why}");
    }

    #[test]
    #[should_panic(expected = "CemSettings.elites = 17: must be in [1, population = 16]")]
    fn more_elites_than_candidates_is_refused() {
        let settings = CemSettings {
            population: 16,
            elites: 17,
            iterations: 1,
            initial_std: 0.5,
            min_std: 0.01,
            seed: 7,
        };
        optimise(&mut Mock, &(), &Duration, &settings, |_| {});
    }
}
