//! Splitting a study's jobs over machines: the shard a process renders
//! (`--shard I/N`, [`Shard`]), the estimated cost of a job
//! ([`estimated_cost`]: rays × the scene's `cost_scale`) and the assignment of jobs to shards ([`assign`]).
//!
//! The assignment depends only on the plan (that is, on the study file)
//! and N, never on the cache, the machine or the time, so every shard of
//! an array computes the same split on its own and no shard needs to talk
//! to another. It is the longest-processing-time-first rule: units of work
//! sorted by estimated cost, most expensive first (ties: plan order), each
//! given to the shard with the least cost so far (ties: the lowest index).
//! A unit is one job, except that every timing render forms a single unit
//! so that the timing table compares times measured on one machine. The
//! rule guarantees that no shard exceeds the mean cost by more than the
//! largest unit (Graham's bound for list scheduling); the tests check it.

use std::fmt;
use std::str::FromStr;

use crate::job::RenderJob;
use crate::plan::{JobRole, PlannedJob};

/// Shard `index` of `count` (1 ≤ index ≤ count), as written `I/N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// The shard, counting from 1 (Slurm's `--array=1-N` task ids).
    pub index: u32,
    /// How many shards the study is split into.
    pub count: u32,
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = String;

    /// Parses `I/N`; the message says what is wrong with the text.
    fn from_str(s: &str) -> Result<Shard, String> {
        let bad = |why: &str| format!("bad shard \"{s}\": {why}");
        let (i, n) = s
            .split_once('/')
            .ok_or_else(|| bad("expected I/N, e.g. 2/8 (shard 2 of 8)"))?;
        let parse = |t: &str, what: &str| {
            t.trim().parse::<u32>().map_err(|_| {
                bad(&format!(
                    "{what} \"{t}\" is not a whole number (expected I/N, e.g. 2/8)"
                ))
            })
        };
        let index = parse(i, "the shard index")?;
        let count = parse(n, "the shard count")?;
        if count == 0 {
            return Err(bad("the shard count must be at least 1"));
        }
        if index == 0 || index > count {
            return Err(bad(&format!(
                "the shard index counts from 1 and must be between 1 and {count}"
            )));
        }
        Ok(Shard { index, count })
    }
}

/// A job's rays: pixels × spp × (1 + light samples), with 256 × 256
/// pixels and 1 light sample where the job does not say (camera rays plus
/// shadow rays); the pixels of a crop window are its share of the film.
pub fn rays(job: &RenderJob) -> u64 {
    let [w, h] = job.resolution.unwrap_or([256, 256]);
    let share = job.crop_window.map_or(1.0, |c| {
        (c[1] - c[0]).clamp(0.0, 1.0) * (c[3] - c[2]).clamp(0.0, 1.0)
    });
    let pixels = (w as f64 * h as f64 * share).round() as u64;
    pixels * job.spp as u64 * (1 + job.light_samples.unwrap_or(1) as u64)
}

/// A job's estimated cost: [`rays`] × the scene's `cost_scale` (what a ray
/// costs there relative to the study's other scenes), rounded. The unit is
/// arbitrary; only ratios matter.
pub fn estimated_cost(job: &RenderJob, cost_scale: f64) -> u64 {
    (rays(job) as f64 * cost_scale).round() as u64
}

/// The shard (0-based) of every job of `jobs` when split `count` ways
/// (module documentation: the rule and its bound). `count` must be ≥ 1.
pub fn assign(jobs: &[PlannedJob], count: u32) -> Vec<u32> {
    let count = count.max(1) as usize;
    // Units: (cost, first job index, members).
    let mut units: Vec<(u64, usize, Vec<usize>)> = Vec::new();
    let mut timing: Option<usize> = None;
    for (i, j) in jobs.iter().enumerate() {
        let c = j.cost;
        if j.role == JobRole::Timing {
            if let Some(u) = timing {
                units[u].0 += c;
                units[u].2.push(i);
                continue;
            }
            timing = Some(units.len());
        }
        units.push((c, i, vec![i]));
    }
    units.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
    let mut load = vec![0u64; count];
    let mut out = vec![0u32; jobs.len()];
    for (cost, _, members) in units {
        let s = (0..count).min_by_key(|&s| (load[s], s)).expect("count ≥ 1");
        load[s] += cost;
        for m in members {
            out[m] = s as u32;
        }
    }
    out
}

/// The indices (into `jobs`) that `shard` renders, in its render order:
/// references first (the report needs them most; they are the largest
/// jobs), then the rest, each in plan order.
pub fn shard_jobs(jobs: &[PlannedJob], shard: Shard) -> Vec<usize> {
    let owner = assign(jobs, shard.count);
    let mine = |i: &usize| owner[*i] + 1 == shard.index;
    let refs = (0..jobs.len()).filter(|i| jobs[*i].role == JobRole::Reference);
    let rest = (0..jobs.len()).filter(|i| jobs[*i].role != JobRole::Reference);
    refs.filter(mine).chain(rest.filter(mine)).collect()
}

/// The estimated cost of each of `count` shards.
pub fn shard_costs(jobs: &[PlannedJob], count: u32) -> Vec<u64> {
    let mut costs = vec![0u64; count.max(1) as usize];
    for (j, s) in jobs.iter().zip(assign(jobs, count)) {
        costs[s as usize] += j.cost;
    }
    costs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_and_rejects_shards() {
        assert_eq!("2/8".parse::<Shard>(), Ok(Shard { index: 2, count: 8 }));
        assert_eq!("4/4".parse::<Shard>().unwrap().to_string(), "4/4");
        assert_eq!(
            "0/4".parse::<Shard>().unwrap_err(),
            "bad shard \"0/4\": the shard index counts from 1 and must be between 1 and 4"
        );
        assert_eq!(
            "5/4".parse::<Shard>().unwrap_err(),
            "bad shard \"5/4\": the shard index counts from 1 and must be between 1 and 4"
        );
        assert_eq!(
            "x/y".parse::<Shard>().unwrap_err(),
            "bad shard \"x/y\": the shard index \"x\" is not a whole number (expected I/N, e.g. 2/8)"
        );
        assert_eq!(
            "3".parse::<Shard>().unwrap_err(),
            "bad shard \"3\": expected I/N, e.g. 2/8 (shard 2 of 8)"
        );
        assert_eq!(
            "1/0".parse::<Shard>().unwrap_err(),
            "bad shard \"1/0\": the shard count must be at least 1"
        );
        assert!("-1/4".parse::<Shard>().is_err());
    }
}
