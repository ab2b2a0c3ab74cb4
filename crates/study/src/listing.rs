//! `nyquist study FILE --plan`: the jobs of a study (index, cache key,
//! role, scene, sampler, spp, seed, estimated cost) as serde data, printed
//! as a table or as JSON, optionally for one shard with the balance of the
//! whole split, and the render seconds of the jobs a cache already holds
//! (per job and summed per shard: the measured balance). Planning renders
//! nothing and writes nothing.

use serde::Serialize;

use crate::cache::Cache;
use crate::plan::{PlannedJob, keyed_jobs, plan};
use crate::shard::{Shard, assign, shard_costs, shard_jobs};
use crate::spec::Study;

/// Schema tag of the JSON listing.
pub const PLAN_SCHEMA: &str = "nyquist-study-plan/1";

/// One job of the listing.
#[derive(Clone, Debug, Serialize)]
pub struct ListedJob {
    /// Position in the plan, counting from 1.
    pub index: usize,
    /// The cache key (`None`: the scene cannot be read; `key_error` says why).
    pub key: Option<String>,
    /// Why the key could not be computed.
    pub key_error: Option<String>,
    /// Why the study needs it.
    pub role: crate::plan::JobRole,
    /// The scene file's stem.
    pub scene: String,
    /// The sampler with its parameters.
    pub sampler: String,
    /// Samples per pixel.
    pub spp: u32,
    /// Light samples (`None`: the scene's).
    pub light_samples: Option<u32>,
    /// The filter (`None`: the scene's).
    pub filter: Option<String>,
    /// Resolution (`None`: the scene's).
    pub resolution: Option<[u32; 2]>,
    /// Seed.
    pub seed: u64,
    /// Estimated cost ([`crate::shard::estimated_cost`], with the scene's `cost_scale`).
    pub cost: u64,
    /// The shard (1-based) that renders it, for the listing's shard count.
    pub shard: u32,
    /// Render seconds of the cached entry (`None`: not in the cache).
    pub seconds: Option<f64>,
}

/// The split over N shards.
#[derive(Clone, Debug, Serialize)]
pub struct Balance {
    /// N.
    pub count: u32,
    /// Estimated cost per shard, shard 1 first.
    pub costs: Vec<u64>,
    /// Jobs per shard.
    pub jobs: Vec<usize>,
    /// Largest shard cost over the mean shard cost.
    pub max_over_mean: f64,
    /// Jobs per shard whose render seconds the cache holds.
    pub measured_jobs: Vec<usize>,
    /// Sum of those render seconds per shard.
    pub measured_seconds: Vec<f64>,
    /// Largest over mean of `measured_seconds` (`None` unless the cache
    /// holds every job).
    pub measured_max_over_mean: Option<f64>,
}

/// What `--plan` prints.
#[derive(Clone, Debug, Serialize)]
pub struct PlanListing {
    /// [`PLAN_SCHEMA`].
    pub schema: &'static str,
    /// The study's name.
    pub study: String,
    /// Whether the `--quick` reduction is planned.
    pub quick: bool,
    /// The backend id in the keys.
    pub backend: String,
    /// Jobs in the study.
    pub total_jobs: usize,
    /// Estimated cost of the whole study.
    pub total_cost: u64,
    /// The largest single job's estimated cost (no shard can be cheaper).
    pub largest_cost: u64,
    /// The shard listed (`None`: every job).
    pub shard: Option<String>,
    /// The split (N = 1 without `--shard`).
    pub balance: Balance,
    /// The jobs listed: all, or the shard's in its render order.
    pub jobs: Vec<ListedJob>,
}

/// The listing of `study`'s plan for `backend_id`, of every job or of one
/// shard's, with the render seconds of the jobs `cache` holds.
pub fn plan_listing(
    study: &Study,
    backend_id: &str,
    shard: Option<Shard>,
    cache: Option<&Cache>,
) -> PlanListing {
    let keyed = keyed_jobs(&plan(study), backend_id);
    let seconds: Vec<Option<f64>> = keyed
        .iter()
        .map(|k| {
            let key = k.key.as_ref().ok()?;
            let meta = cache?.meta(&key.key)?;
            (meta.canonical == key.canonical).then_some(meta.seconds)
        })
        .collect();
    let planned: Vec<PlannedJob> = keyed
        .iter()
        .map(|k| PlannedJob {
            job: k.job.clone(),
            role: k.role,
            cost: k.cost,
        })
        .collect();
    let count = shard.map_or(1, |s| s.count);
    let owner = assign(&planned, count);
    let costs = shard_costs(&planned, count);
    let mut per_shard = vec![0usize; count as usize];
    let mut measured_jobs = vec![0usize; count as usize];
    let mut measured_seconds = vec![0f64; count as usize];
    for (&s, t) in owner.iter().zip(&seconds) {
        per_shard[s as usize] += 1;
        if let Some(t) = t {
            measured_jobs[s as usize] += 1;
            measured_seconds[s as usize] += t;
        }
    }
    let all_measured = measured_jobs.iter().sum::<usize>() == keyed.len();
    let measured_max_over_mean = all_measured.then(|| {
        let mean = measured_seconds.iter().sum::<f64>() / count as f64;
        let max = measured_seconds.iter().copied().fold(0.0, f64::max);
        if mean > 0.0 { max / mean } else { 1.0 }
    });
    let total_cost: u64 = costs.iter().sum();
    let max = costs.iter().copied().max().unwrap_or(0);
    let mean = total_cost as f64 / count as f64;
    let order: Vec<usize> = match shard {
        Some(s) => shard_jobs(&planned, s),
        None => (0..keyed.len()).collect(),
    };
    let jobs = order
        .into_iter()
        .map(|i| {
            let k = &keyed[i];
            let j = &k.job;
            ListedJob {
                index: i + 1,
                key: k.key.as_ref().ok().map(|k| k.key.clone()),
                key_error: k.key.as_ref().err().cloned(),
                role: k.role,
                scene: j
                    .scene
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                sampler: j.sampler.to_string(),
                spp: j.spp,
                light_samples: j.light_samples,
                filter: j.filter.as_ref().map(|f| f.to_string()),
                resolution: j.resolution,
                seed: j.seed,
                cost: k.cost,
                shard: owner[i] + 1,
                seconds: seconds[i],
            }
        })
        .collect();
    PlanListing {
        schema: PLAN_SCHEMA,
        study: study.spec.study.name.clone(),
        quick: study.quick,
        backend: backend_id.to_string(),
        total_jobs: keyed.len(),
        total_cost,
        largest_cost: planned.iter().map(|p| p.cost).max().unwrap_or(0),
        shard: shard.map(|s| s.to_string()),
        balance: Balance {
            count,
            costs,
            jobs: per_shard,
            max_over_mean: if mean > 0.0 { max as f64 / mean } else { 1.0 },
            measured_jobs,
            measured_seconds,
            measured_max_over_mean,
        },
        jobs,
    }
}

impl PlanListing {
    /// The listing as JSON (pretty-printed).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a listing serialises")
    }

    /// The listing as a plain-text table with a summary line.
    pub fn to_table(&self) -> String {
        let mut rows: Vec<[String; 11]> = vec![
            [
                "index", "key", "role", "scene", "sampler", "spp", "light", "filter", "seed",
                "cost", "seconds",
            ]
            .map(String::from),
        ];
        for j in &self.jobs {
            rows.push([
                j.index.to_string(),
                j.key.clone().unwrap_or_else(|| "-".into()),
                format!("{:?}", j.role).to_lowercase(),
                j.scene.clone(),
                j.sampler.clone(),
                j.spp.to_string(),
                j.light_samples.map_or("-".into(), |n| n.to_string()),
                j.filter.clone().unwrap_or_else(|| "-".into()),
                j.seed.to_string(),
                j.cost.to_string(),
                j.seconds.map_or("-".into(), |t| format!("{t:.3}")),
            ]);
        }
        let mut widths = [0usize; 11];
        for r in &rows {
            for (w, c) in widths.iter_mut().zip(r) {
                *w = (*w).max(c.chars().count());
            }
        }
        let mut out = String::new();
        for r in &rows {
            let cells: Vec<String> = r
                .iter()
                .zip(widths)
                .enumerate()
                .map(|(i, (c, w))| {
                    let pad = w - c.chars().count();
                    // numbers right-aligned
                    if matches!(i, 0 | 5 | 6 | 8 | 9 | 10) {
                        format!("{}{c}", " ".repeat(pad))
                    } else {
                        format!("{c}{}", " ".repeat(pad))
                    }
                })
                .collect();
            out.push_str(cells.join("  ").trim_end());
            out.push('\n');
        }
        let b = &self.balance;
        let listed: u64 = self.jobs.iter().map(|j| j.cost).sum();
        match &self.shard {
            Some(s) => out.push_str(&format!(
                "shard {s}: {} of {} job(s), cost {listed} of {}; {} shards: cost max/mean {:.3}, largest job {}\n",
                self.jobs.len(),
                self.total_jobs,
                self.total_cost,
                b.count,
                b.max_over_mean,
                self.largest_cost
            )),
            None => out.push_str(&format!(
                "{} job(s), total cost {}, largest job {}\n",
                self.total_jobs, self.total_cost, self.largest_cost
            )),
        }
        let measured: usize = b.measured_jobs.iter().sum();
        if measured > 0 {
            let secs: Vec<String> = b
                .measured_seconds
                .iter()
                .map(|t| format!("{t:.1}"))
                .collect();
            out.push_str(&format!(
                "measured (cache): {measured} of {} job(s); render seconds per shard: {}{}\n",
                self.total_jobs,
                secs.join(", "),
                b.measured_max_over_mean
                    .map_or(String::new(), |r| format!("; max/mean {r:.3}"))
            ));
        }
        for j in self.jobs.iter().filter(|j| j.key.is_none()) {
            out.push_str(&format!(
                "job {}: no cache key: {}\n",
                j.index,
                j.key_error.as_deref().unwrap_or("")
            ));
        }
        out
    }
}
