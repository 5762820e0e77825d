//! From load cases to independent solver jobs: the planner alone enumerates them (walk paths,
//! sweep offsets, crowd realisations), and the solver executes what it is given.
//!
//! A job is pure: the checked scenario and the job in, one result out, no shared state. So
//! jobs run in any order, on any number of threads (see `solve::run`), and a large study can
//! be split across machines by job index and merged.

use serde::{Deserialize, Serialize};

pub use crate::model::crowd_size;
use crate::model::{Checked, Deck, DeckLine, LoadCase, Path, Scenario, Section};

/// One unit of solver work.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Job {
    /// One walker crossing on one path line.
    Walker(WalkerJob),
    /// One realisation of a crowd at one density.
    Crowd(CrowdJob),
}

impl Job {
    /// The variant of the parameter study the job runs on (0 without one).
    pub fn variant(&self) -> usize {
        match self {
            Job::Walker(job) => job.variant,
            Job::Crowd(job) => job.variant,
        }
    }

    /// A rough measure of the job's cost, for progress bars and their time left: the
    /// body-seconds it simulates. A walker's crossing counts as one body for the deck length
    /// in metres (a crossing at 1 m/s); a crowd realisation as every pedestrian on the deck
    /// through the warm-up and the analysed window.
    pub fn work(&self, scenario: &Scenario) -> f64 {
        match self {
            Job::Walker(_) => scenario.deck.length(),
            Job::Crowd(job) => match &scenario.cases[job.case] {
                LoadCase::Crowd(crowd) => {
                    let n = crowd_size(crowd.densities[job.density], scenario.deck.area());
                    n as f64 * (crowd.warmup + crowd.duration)
                }
                LoadCase::Pedestrian(_) | LoadCase::Code(_) => scenario.deck.length(),
            },
        }
    }
}

/// One walker crossing: a `pedestrian` case, or one offset of its sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WalkerJob {
    /// The variant of the parameter study ([`Scenario::variant_count`]).
    pub variant: usize,
    /// Index into `Scenario::cases` (a [`LoadCase::Pedestrian`]).
    pub case: usize,
    pub path: WalkPath,
    /// The offset when the case is a sweep (`path offset … to … step …`), m.
    pub offset: Option<f64>,
}

/// A walker's path line across the deck, resolved to one line (a sweep is one job per offset).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WalkPath {
    /// Along a deck line, moved `inset` metres towards the centreline (never past it).
    Along {
        #[serde(with = "line_name")]
        line: DeckLine,
        inset: f64,
    },
    /// A constant offset from the G axis, m, positive towards C.
    Offset(f64),
}

/// A deck line as its keyword (`"A"`, `"centreline"`), as scenarios write it.
mod line_name {
    use serde::{Deserialize, Deserializer, Serializer, de::Error};

    use crate::model::DeckLine;

    const LINES: [(DeckLine, &str); 4] = [
        (DeckLine::A, "A"),
        (DeckLine::C, "C"),
        (DeckLine::G, "G"),
        (DeckLine::Centreline, "centreline"),
    ];

    pub fn serialize<S: Serializer>(line: &DeckLine, s: S) -> Result<S::Ok, S::Error> {
        let (_, word) = LINES.iter().find(|(l, _)| l == line).expect("every line");
        s.serialize_str(word)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<DeckLine, D::Error> {
        let word = String::deserialize(d)?;
        LINES
            .iter()
            .find(|(_, w)| *w == word)
            .map(|(line, _)| *line)
            .ok_or_else(|| D::Error::custom(format!("unknown deck line `{word}`")))
    }
}

impl WalkPath {
    /// Lateral position of the path at `station`, measured from G (positive towards C): the
    /// offset, or the deck line interpolated linearly in station between sections.
    pub fn lateral(&self, deck: &Deck, station: f64) -> f64 {
        match *self {
            WalkPath::Offset(offset) => offset,
            WalkPath::Along { line, inset } => {
                let at = deck.locate(station);
                let k = at.section;
                let lerp = |f: fn(&Section) -> f64| {
                    let here = f(&deck.sections[k]);
                    if at.t == 0.0 {
                        here
                    } else {
                        here + at.t * (f(&deck.sections[k + 1]) - here)
                    }
                };
                let (a, c) = (lerp(|s| s.a), lerp(|s| s.c));
                let centre = 0.5 * (a + c);
                let on_line = match line {
                    DeckLine::A => a,
                    DeckLine::C => c,
                    DeckLine::G => 0.0,
                    DeckLine::Centreline => centre,
                };
                on_line + (centre - on_line).clamp(-inset, inset)
            }
        }
    }
}

/// One realisation of a `crowd` case: its random stream is keyed by (the case's seed, `case`,
/// `density`, `run`) (see `solve::crowd_study::JobId::rng`), not by the variant: every variant
/// of a parameter study walks the same crowds (common random numbers), so that the difference
/// between variants is the parameter's effect and not Monte Carlo noise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct CrowdJob {
    /// The variant of the parameter study ([`Scenario::variant_count`]).
    pub variant: usize,
    /// Index into `Scenario::cases` (a [`LoadCase::Crowd`]).
    pub case: usize,
    /// Index into the case's densities.
    pub density: usize,
    /// Realisation number, from 0.
    pub run: u32,
}

/// The jobs of a scenario, variant by variant of its parameter study (the variant is the
/// outermost loop, so that each variant's jobs are consecutive), and within a variant in case
/// order: one per `pedestrian` case, one per offset of a sweep, and for a crowd one per
/// density and run (all runs of a density together).
pub fn plan(scenario: &Checked<Scenario>) -> Vec<Job> {
    let mut jobs = Vec::new();
    for variant in 0..scenario.variant_count() {
        variant_jobs(scenario, variant, &mut jobs);
    }
    jobs
}

/// The jobs of one variant, in case order.
fn variant_jobs(scenario: &Scenario, variant: usize, jobs: &mut Vec<Job>) {
    for (case, load) in scenario.cases.iter().enumerate() {
        let walker = match load {
            LoadCase::Pedestrian(walker) => walker,
            LoadCase::Crowd(crowd) => {
                let runs = crowd_jobs(case, crowd.densities.len(), crowd.runs);
                jobs.extend(runs.map(|job| Job::Crowd(CrowdJob { variant, ..job })));
                continue;
            }
            // Design-code cases are computed by `solve::code`, not planned into jobs yet.
            LoadCase::Code(_) => continue,
        };
        let walker_job = |path, offset| {
            Job::Walker(WalkerJob {
                variant,
                case,
                path,
                offset,
            })
        };
        match &walker.path {
            Path::Along { line, inset } => jobs.push(walker_job(
                WalkPath::Along {
                    line: *line,
                    inset: *inset,
                },
                None,
            )),
            Path::Offset(d) => jobs.push(walker_job(WalkPath::Offset(*d), None)),
            Path::Sweep(offsets) => jobs.extend(
                offsets
                    .iter()
                    .map(|&d| walker_job(WalkPath::Offset(d), Some(d))),
            ),
        }
    }
}

/// The realisations of a crowd case, density by density, run by run (of variant 0).
pub fn crowd_jobs(case: usize, densities: usize, runs: u32) -> impl Iterator<Item = CrowdJob> {
    (0..densities).flat_map(move |density| {
        (0..runs).map(move |run| CrowdJob {
            variant: 0,
            case,
            density,
            run,
        })
    })
}

/// One machine's share of a study split over `count` machines (`fbs run --shard K/N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// From 0, as Slurm array indices (`--array=0-15`) and Kubernetes completion indices count.
    pub index: usize,
    pub count: usize,
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The indices into `work` (each job's [`Job::work`]) of every shard's jobs, in job order:
/// the longest-processing-time rule, which hands each job, heaviest first, to the shard with
/// the least work so far (ties to the earlier job and the lower shard). No shard then carries
/// more than 4/3 of the best possible largest share, and the split depends only on the plan,
/// so every machine computes the same one on its own.
pub fn shard(work: &[f64], count: usize) -> Vec<Vec<usize>> {
    assert!(count >= 1, "at least one shard");
    let mut order: Vec<usize> = (0..work.len()).collect();
    order.sort_by(|&a, &b| work[b].total_cmp(&work[a]).then(a.cmp(&b)));
    let mut load = vec![0.0_f64; count];
    let mut shards = vec![Vec::new(); count];
    for job in order {
        let lightest = (0..count)
            .min_by(|&a, &b| load[a].total_cmp(&load[b]).then(a.cmp(&b)))
            .expect("at least one shard");
        load[lightest] += work[job];
        shards[lightest].push(job);
    }
    for jobs in &mut shards {
        jobs.sort_unstable();
    }
    shards
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cover_every_job_once_and_balance_the_work() {
        // Three heavy crowd densities of 4 runs and a few light walkers.
        let mut work = vec![40.0; 3];
        work.extend([500.0; 4]);
        work.extend([900.0; 4]);
        work.extend([1400.0; 4]);
        for count in [1, 2, 3, 7, 20] {
            let shards = shard(&work, count);
            assert_eq!(shards.len(), count);
            let mut all: Vec<usize> = shards.concat();
            all.sort_unstable();
            assert_eq!(all, (0..work.len()).collect::<Vec<_>>(), "{count} shards");
            let loads: Vec<f64> = shards
                .iter()
                .map(|s| s.iter().map(|&j| work[j]).sum())
                .collect();
            let total: f64 = work.iter().sum();
            let heaviest = work.iter().cloned().fold(0.0, f64::max);
            // Graham's bound for the rule: within 4/3 of the optimum, itself at least the
            // mean share and the heaviest job.
            let bound = 4.0 / 3.0 * (total / count as f64).max(heaviest);
            assert!(loads.iter().all(|&l| l <= bound), "{count}: {loads:?}");
        }
        // Two shards: 3 × 1400 + 900 + 500 … balance to within one light job.
        let halves = shard(&work, 2);
        let load = |s: &[usize]| s.iter().map(|&j| work[j]).sum::<f64>();
        assert!((load(&halves[0]) - load(&halves[1])).abs() <= 40.0);
    }

    #[test]
    fn the_split_is_a_function_of_the_work_alone() {
        let work = [3.0, 1.0, 3.0, 2.0, 2.0, 1.0];
        // Heaviest first: 0 and 2 (3 each) open shards 0 and 1, 3 and 4 (2 each) fill shard 2,
        // then 1 and 5 go to shards 0 and 1.
        assert_eq!(shard(&work, 3), [vec![0, 1], vec![2, 5], vec![3, 4]]);
        assert_eq!(shard(&[], 4), vec![Vec::<usize>::new(); 4]);
    }
}
