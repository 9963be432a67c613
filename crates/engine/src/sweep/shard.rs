//! Which slice of a sweep this process runs: `--shard K/N`, or the index a cluster's job array
//! gives it (Slurm job arrays, Kubernetes Indexed Jobs).

use std::fmt;

/// Shard `k` of `n` (0-based): the points whose index is `k` modulo `n`. Round robin rather than
/// blocks, so the long and short points of a plan spread evenly over the shards.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 0 <= k < n.
    pub k: usize,
    /// How many shards there are, >= 1.
    pub n: usize,
}

impl Shard {
    /// The whole sweep in one process.
    pub const ALL: Shard = Shard { k: 0, n: 1 };

    /// A shard `k` of `n`, checked.
    pub fn new(k: usize, n: usize) -> Result<Self, String> {
        if n == 0 || k >= n {
            return Err(format!("shard {k}/{n}: allowed 0 <= K < N, N >= 1"));
        }
        Ok(Self { k, n })
    }

    /// Parses `K/N`.
    pub fn parse(s: &str) -> Result<Self, String> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| format!("--shard {s:?}: allowed K/N, e.g. 0/4"))?;
        let num = |x: &str| {
            x.trim().parse::<usize>().map_err(|_| {
                format!("--shard {s:?}: K and N must be whole numbers (K/N, e.g. 0/4)")
            })
        };
        Self::new(num(k)?, num(n)?)
    }

    /// Whether the point with this index is this shard's.
    pub fn owns(&self, index: usize) -> bool {
        index % self.n == self.k
    }

    /// The shard named by the environment, in this order: Slurm's job array
    /// (`SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN` of `SLURM_ARRAY_TASK_COUNT`: arrays may start
    /// at 1), then a Kubernetes Indexed Job's `JOB_COMPLETION_INDEX` of `shards` (Kubernetes does
    /// not tell a pod the job's completion count, so `--shards N` must). `None`: neither is set.
    pub fn from_env(
        get: impl Fn(&str) -> Option<String>,
        shards: Option<usize>,
    ) -> Result<Option<Self>, String> {
        let num = |name: &str| -> Result<Option<usize>, String> {
            get(name)
                .map(|v| {
                    v.trim().parse::<usize>().map_err(|_| {
                        format!("environment variable {name}={v:?}: allowed a whole number")
                    })
                })
                .transpose()
        };
        if let Some(id) = num("SLURM_ARRAY_TASK_ID")? {
            let count = num("SLURM_ARRAY_TASK_COUNT")?.ok_or(
                "SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not (a job array sets both)",
            )?;
            let min = num("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let k = id.checked_sub(min).ok_or_else(|| {
                format!("SLURM_ARRAY_TASK_ID {id} is below SLURM_ARRAY_TASK_MIN {min}")
            })?;
            return Self::new(k, count).map(Some);
        }
        if let Some(k) = num("JOB_COMPLETION_INDEX")? {
            let n = shards.ok_or(
                "JOB_COMPLETION_INDEX is set: pass --shards N, the Indexed Job's completions",
            )?;
            return Self::new(k, n).map(Some);
        }
        Ok(None)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| {
            vars.iter()
                .find(|(n, _)| *n == k)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn slurm_arrays_may_start_at_one() {
        let s = Shard::from_env(
            env(&[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "3"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
            ]),
            None,
        );
        assert_eq!(s, Ok(Some(Shard { k: 2, n: 3 })));
        let zero_based = Shard::from_env(
            env(&[
                ("SLURM_ARRAY_TASK_ID", "0"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
            ]),
            None,
        );
        assert_eq!(zero_based, Ok(Some(Shard { k: 0, n: 4 })));
    }

    #[test]
    fn a_kubernetes_index_needs_the_shard_count() {
        let e = [("JOB_COMPLETION_INDEX", "1")];
        assert!(Shard::from_env(env(&e), None).is_err());
        assert_eq!(
            Shard::from_env(env(&e), Some(2)),
            Ok(Some(Shard { k: 1, n: 2 }))
        );
        assert_eq!(
            Shard::from_env(env(&e), Some(1)).map(|_| ()),
            Err("shard 1/1: allowed 0 <= K < N, N >= 1".to_string())
        );
        assert_eq!(Shard::from_env(env(&[]), Some(2)), Ok(None));
    }

    #[test]
    fn shards_split_the_points_round_robin_and_cover_each_once() {
        let n = 3;
        for i in 0..20 {
            let owners = (0..n).filter(|&k| Shard { k, n }.owns(i)).count();
            assert_eq!(owners, 1);
        }
        assert_eq!(Shard::parse("1/3"), Ok(Shard { k: 1, n: 3 }));
        assert!(Shard::parse("3/3").is_err() && Shard::parse("x").is_err());
    }
}
