//! The run list of a sweep: grid points times seeds, each with a stable key and a seed
//! derived from the master seed, and the disjoint shards of that list.
//!
//! Order: grid axes sorted by name, the first axis varying slowest, values in spec order,
//! and the seed indices fastest, so `index = point * n_seeds + seed_position`.
//!
//! Derivation (engine version [`ENGINE_VERSION`](super::ENGINE_VERSION)): with `canon` the JSON
//! array of `[name, kind, canonical value]` triples of the grid point, in name order,
//!
//! - `seed = u64_le(SHA-256("pidr-bench sweep seed v1\0" || master_seed_le || seed_index_le || canon)[..8])`
//! - `key  = hex(SHA-256("pidr-bench sweep key v1\0" || seed_index_le || canon)[..8])`
//!
//! so a run's seed depends only on the master seed, its grid point and its seed index, never
//! on the thread count, the shard or the order in which runs finish. With
//! `common_random_numbers = true` the seed leaves `canon` out: the runs of one seed index
//! share their seed at every grid point (common random numbers), while keys stay distinct. Growing the seed list
//! (`seeds = [8, 9, ...]`) adds new independent runs and leaves the old ones unchanged. All
//! methods of one run share its seed, so they see the same data.

use std::collections::{BTreeMap, HashMap};
use std::fmt;
use std::str::FromStr;

use sha2::{Digest, Sha256};

use super::error::{Error, Result};
use super::spec::SweepSpec;
use super::value::ParamValue;

const SEED_DOMAIN: &[u8] = b"pidr-bench sweep seed v1\0";
/// The grid-point bytes of every run seed under common random numbers (no grid point's
/// canonical form is empty: a grid-less spec's is `[]`).
const COMMON_POINT: &[u8] = b"";
const KEY_DOMAIN: &[u8] = b"pidr-bench sweep key v1\0";

/// One run of a sweep: a grid point and a seed, evaluated with every method.
#[derive(Debug, Clone, PartialEq)]
pub struct RunPoint {
    /// Position in the full run list (0-based, the order of `results.csv`).
    pub index: usize,
    /// Index of the grid point (0-based; `index / n_seeds`).
    pub point: usize,
    /// Stable key: 16 hex digits hashed from the grid point and the seed index.
    pub key: String,
    /// Grid parameter values at this point (empty for an empty grid).
    pub params: BTreeMap<String, ParamValue>,
    /// The seed index (replicate number) from the spec's `seeds`.
    pub seed_index: u64,
    /// The run's seed, derived from the master seed, the grid point and the seed index.
    pub seed: u64,
    /// Methods to evaluate, in spec order.
    pub methods: Vec<String>,
}

impl RunPoint {
    fn param(&self, name: &str) -> Result<&ParamValue> {
        self.params.get(name).ok_or_else(|| Error::Param {
            name: name.to_owned(),
            problem: format!(
                "not in this sweep's grid (grid parameters: {})",
                self.params.keys().cloned().collect::<Vec<_>>().join(", ")
            ),
        })
    }

    fn wrong_kind(name: &str, wanted: &str, value: &ParamValue) -> Error {
        Error::Param {
            name: name.to_owned(),
            problem: format!("is the {} {value}, not {wanted}", value.kind_tag()),
        }
    }

    /// A float (or integer, converted) grid parameter; `Ok(None)` when the grid does not set
    /// it, so the caller can fall back to its default.
    ///
    /// # Errors
    /// [`Error::Param`] if the parameter is a string.
    pub fn f64_param(&self, name: &str) -> Result<Option<f64>> {
        self.params
            .get(name)
            .map(|v| {
                v.as_f64()
                    .ok_or_else(|| Self::wrong_kind(name, "a number", v))
            })
            .transpose()
    }

    /// An integer grid parameter; `Ok(None)` when the grid does not set it.
    ///
    /// # Errors
    /// [`Error::Param`] if the parameter is not an integer.
    pub fn int_param(&self, name: &str) -> Result<Option<i64>> {
        self.params
            .get(name)
            .map(|v| {
                v.as_i64()
                    .ok_or_else(|| Self::wrong_kind(name, "an integer", v))
            })
            .transpose()
    }

    /// A string grid parameter; `Ok(None)` when the grid does not set it.
    ///
    /// # Errors
    /// [`Error::Param`] if the parameter is not a string.
    pub fn str_param(&self, name: &str) -> Result<Option<&str>> {
        self.params
            .get(name)
            .map(|v| {
                v.as_str()
                    .ok_or_else(|| Self::wrong_kind(name, "a string", v))
            })
            .transpose()
    }

    /// A grid parameter that must be present, whatever its kind.
    ///
    /// # Errors
    /// [`Error::Param`] if the grid does not set it.
    pub fn required_param(&self, name: &str) -> Result<&ParamValue> {
        self.param(name)
    }

    /// `name=value, ...` of the grid point, then the seed index (for messages).
    pub fn describe(&self) -> String {
        self.params
            .iter()
            .map(|(k, v)| format!("{k}={v}"))
            .chain(std::iter::once(format!("seed_index={}", self.seed_index)))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The `K`-th of `N` disjoint slices of a run list (1-based `K`): the runs whose index `i`
/// has `i % N == K - 1`.
///
/// Shards split one sweep over many machines; [`merge`](super::merge) joins their output
/// directories into one that is byte-identical to an unsharded run. A SLURM job array:
///
/// ```text
/// #!/bin/bash
/// # sweep.sbatch: one array task per shard
/// #SBATCH --job-name=pidr-sweep
/// #SBATCH --array=1-16
/// #SBATCH --cpus-per-task=16
/// #SBATCH --time=04:00:00
/// # --resume lets a requeued or preempted task continue where it stopped.
/// pidr-bench sweep --spec s.toml --shard ${SLURM_ARRAY_TASK_ID}/16 \
///     --out shard-${SLURM_ARRAY_TASK_ID} --threads ${SLURM_CPUS_PER_TASK} --resume
/// ```
///
/// ```text
/// jobid=$(sbatch --parsable sweep.sbatch)
/// sbatch --dependency=afterok:${jobid} --wrap 'pidr-bench merge --out merged shard-*'
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    k: usize,
    n: usize,
}

impl Shard {
    /// The `k`-th of `n` shards.
    ///
    /// # Errors
    /// [`Error::InvalidOption`] (field `shard`) unless `1 <= k <= n`.
    pub fn new(k: usize, n: usize) -> Result<Self> {
        if n == 0 || k == 0 || k > n {
            return Err(Error::InvalidOption {
                field: "shard".into(),
                value: format!("{k}/{n}"),
                allowed: "K/N with 1 <= K <= N (K is 1-based)".into(),
            });
        }
        Ok(Self { k, n })
    }

    /// The 1-based shard number `K`.
    pub fn k(&self) -> usize {
        self.k
    }

    /// The shard count `N`.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Whether the run with this index belongs to the shard.
    pub fn contains(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }

    /// The shard of `n` that holds the run with this index.
    pub(crate) fn of(index: usize, n: usize) -> Self {
        Self {
            k: index % n + 1,
            n,
        }
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

/// Parses `K/N` (the `--shard` argument).
impl FromStr for Shard {
    type Err = Error;

    fn from_str(text: &str) -> Result<Self> {
        let bad = || Error::InvalidOption {
            field: "shard".into(),
            value: format!("{text:?}"),
            allowed: "K/N with integers 1 <= K <= N, e.g. 3/16".into(),
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Self::new(k, n)
    }
}

impl SweepSpec {
    /// The grid points in run order (the cartesian product of the axes).
    pub fn grid_points(&self) -> Vec<BTreeMap<String, ParamValue>> {
        let mut points = vec![BTreeMap::new()];
        for axis in &self.grid {
            points = points
                .into_iter()
                .flat_map(|point| {
                    axis.values.iter().map(move |value| {
                        let mut next = point.clone();
                        next.insert(axis.name.clone(), value.clone());
                        next
                    })
                })
                .collect();
        }
        points
    }

    /// The full run list, in index order.
    ///
    /// # Errors
    /// [`Error::KeyCollision`] if two runs hash to the same key (astronomically unlikely).
    pub fn plan(&self) -> Result<Vec<RunPoint>> {
        let n_seeds = self.seeds.len();
        let mut runs = Vec::with_capacity(self.n_runs());
        let mut seen: HashMap<String, usize> = HashMap::with_capacity(self.n_runs());
        for (point, params) in self.grid_points().into_iter().enumerate() {
            let canon = canonical_params(&params);
            for (position, &seed_index) in self.seeds.iter().enumerate() {
                let index = point * n_seeds + position;
                let key = run_key(&canon, seed_index);
                if let Some(&first) = seen.get(&key) {
                    return Err(Error::KeyCollision {
                        first,
                        second: index,
                        key,
                    });
                }
                seen.insert(key.clone(), index);
                runs.push(RunPoint {
                    index,
                    point,
                    key,
                    params: params.clone(),
                    seed_index,
                    seed: if self.common_random_numbers {
                        run_seed(self.master_seed, COMMON_POINT, seed_index)
                    } else {
                        run_seed(self.master_seed, &canon, seed_index)
                    },
                    methods: self.methods.clone(),
                });
            }
        }
        Ok(runs)
    }
}

/// The JSON array of `[name, kind, canonical value]` triples, in name order.
fn canonical_params(params: &BTreeMap<String, ParamValue>) -> Vec<u8> {
    let triples: Vec<(&str, &str, String)> = params
        .iter()
        .map(|(name, value)| (name.as_str(), value.kind_tag(), value.canonical()))
        .collect();
    // Serialising tuples of strings to JSON cannot fail.
    serde_json::to_vec(&triples).unwrap_or_default()
}

fn run_seed(master_seed: u64, canon: &[u8], seed_index: u64) -> u64 {
    let digest = Sha256::new()
        .chain_update(SEED_DOMAIN)
        .chain_update(master_seed.to_le_bytes())
        .chain_update(seed_index.to_le_bytes())
        .chain_update(canon)
        .finalize();
    let mut bytes = [0u8; 8];
    bytes.copy_from_slice(&digest[..8]);
    u64::from_le_bytes(bytes)
}

fn run_key(canon: &[u8], seed_index: u64) -> String {
    let digest = Sha256::new()
        .chain_update(KEY_DOMAIN)
        .chain_update(seed_index.to_le_bytes())
        .chain_update(canon)
        .finalize();
    digest[..8].iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{ParamKind, SweepSchema};

    fn spec(seeds: &str, master_seed: u64) -> SweepSpec {
        let schema = SweepSchema::new(&["b"], &["m"])
            .with_param("a", ParamKind::int(0, 9))
            .with_param("z", ParamKind::choice(&["x", "y"]));
        let text = format!(
            "name = \"t\"\nbase = \"b\"\nmethods = [\"m\"]\nseeds = {seeds}\n\
             master_seed = {master_seed}\n[grid]\nz = [\"y\", \"x\"]\na = [3, 1, 2]\n"
        );
        SweepSpec::from_toml_str(&text, "t", &schema).expect("valid spec")
    }

    #[test]
    fn plan_varies_first_axis_slowest_and_seeds_fastest() {
        let runs = spec("2", 7).plan().expect("plan");
        assert_eq!(runs.len(), 12);
        let listed: Vec<(i64, &str, u64)> = runs
            .iter()
            .map(|r| {
                (
                    r.params["a"].as_i64().unwrap(),
                    r.params["z"].as_str().unwrap(),
                    r.seed_index,
                )
            })
            .collect();
        assert_eq!(
            &listed[..5],
            &[
                (3, "y", 0),
                (3, "y", 1),
                (3, "x", 0),
                (3, "x", 1),
                (1, "y", 0)
            ]
        );
        for (i, run) in runs.iter().enumerate() {
            assert_eq!(run.index, i);
            assert_eq!(run.point, i / 2);
        }
    }

    #[test]
    fn common_random_numbers_share_seeds_across_grid_points_only() {
        let crn = |on: bool| {
            let schema = SweepSchema::new(&["b"], &["m"]).with_param("a", ParamKind::int(0, 9));
            let text = format!(
                "name = \"t\"\nbase = \"b\"\nmethods = [\"m\"]\nseeds = 2\n\
                 master_seed = 7\ncommon_random_numbers = {on}\n[grid]\na = [1, 2, 3]\n"
            );
            SweepSpec::from_toml_str(&text, "t", &schema).expect("valid spec")
        };
        // a sweep directory of one mode is never resumed in the other
        assert_ne!(
            crate::sweep::store::sweep_hash(&crn(true), ""),
            crate::sweep::store::sweep_hash(&crn(false), "")
        );
        let (paired, independent) = (crn(true).plan().unwrap(), crn(false).plan().unwrap());
        for seed_index in [0, 1] {
            let seeds = |runs: &[RunPoint]| -> Vec<u64> {
                runs.iter()
                    .filter(|r| r.seed_index == seed_index)
                    .map(|r| r.seed)
                    .collect()
            };
            let p = seeds(&paired);
            assert!(p.iter().all(|s| *s == p[0]), "one seed per seed index");
            let i = seeds(&independent);
            assert!(i[0] != i[1] && i[1] != i[2], "independent by default");
        }
        assert_ne!(paired[0].seed, paired[1].seed, "seed indices still differ");
        // the keys (the run files) do not depend on the option
        let keys = |runs: &[RunPoint]| runs.iter().map(|r| r.key.clone()).collect::<Vec<_>>();
        assert_eq!(keys(&paired), keys(&independent));
    }

    #[test]
    fn seed_count_and_equal_seed_list_give_the_same_runs() {
        assert_eq!(
            spec("3", 7).plan().unwrap(),
            spec("[0, 1, 2]", 7).plan().unwrap()
        );
    }

    #[test]
    fn extending_the_seed_list_keeps_existing_runs() {
        let short = spec("[0, 1]", 7).plan().unwrap();
        let long = spec("[0, 1, 2]", 7).plan().unwrap();
        for run in &short {
            let same = long.iter().find(|r| r.key == run.key).expect("kept");
            assert_eq!((same.seed, &same.params), (run.seed, &run.params));
        }
    }

    #[test]
    fn master_seed_changes_seeds_but_not_keys() {
        let a = spec("2", 7).plan().unwrap();
        let b = spec("2", 8).plan().unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x.key, y.key);
            assert_ne!(x.seed, y.seed);
        }
    }

    #[test]
    fn seeds_and_keys_are_distinct_within_a_plan() {
        let runs = spec("4", 7).plan().unwrap();
        let mut seeds: Vec<u64> = runs.iter().map(|r| r.seed).collect();
        seeds.sort_unstable();
        seeds.dedup();
        assert_eq!(seeds.len(), runs.len());
        assert!(runs.iter().all(|r| r.key.len() == 16));
    }

    #[test]
    fn shard_parses_and_partitions_the_indices() {
        let shards: Vec<Shard> = ["1/3", "2/3", "3/3"]
            .iter()
            .map(|s| s.parse().expect("valid shard"))
            .collect();
        for i in 0..30 {
            assert_eq!(shards.iter().filter(|s| s.contains(i)).count(), 1);
            assert!(Shard::of(i, 3).contains(i));
        }
        assert_eq!(shards[1].to_string(), "2/3");
    }

    #[test]
    fn shard_rejects_out_of_range_and_malformed_text() {
        for text in ["4/3", "0/2", "1/0", "x/3", "3", "1/2/3", "-1/3"] {
            let err = text.parse::<Shard>().expect_err(text);
            assert!(
                matches!(&err, Error::InvalidOption { field, .. } if field == "shard"),
                "{text}: {err}"
            );
        }
    }

    #[test]
    fn typed_param_accessors_check_kinds() {
        let run = &spec("1", 7).plan().unwrap()[0];
        assert_eq!(run.f64_param("a").unwrap(), Some(3.0));
        assert_eq!(run.int_param("a").unwrap(), Some(3));
        assert_eq!(run.str_param("z").unwrap(), Some("y"));
        assert_eq!(run.f64_param("missing").unwrap(), None);
        assert!(run.int_param("z").is_err());
        assert!(run.required_param("missing").is_err());
        assert_eq!(run.describe(), "a=3, z=y, seed_index=0");
    }
}
