//! Sharded campaigns on the command line, for the engines people already run (GNU parallel,
//! Slurm job arrays, Kubernetes Indexed Jobs): `parafoil montecarlo … --shard K/N --records FILE`
//! flies runs K, K + N, … and writes their records; `parafoil merge FILES…` checks every file
//! against the campaign (the library's fingerprint and per-run checks, [`Campaign::merge`]) and
//! prints the report of the whole campaign, byte for byte the unsplit run's.
//!
//! A records file is one JSON object: the format tag, the scenario document as given, the command
//! line's campaign choices, the shard, the campaign fingerprint and the per-run records. Floats
//! are written as Rust's shortest round-trip text in strings (`"12.5"`, `"NaN"`): a failed run's
//! NaN survives, and parsing them back is exact, which JSON numbers through serde_json's default
//! parser are not guaranteed to be.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use parafoil_planner::error::invalid;
use parafoil_planner::montecarlo::{Campaign, Records, RunFailure, RunResult, Shard, MAX_SHARDS};
use parafoil_planner::Error;
use serde::{Deserialize, Serialize};

use super::sim::{build_campaign, print_report, CampaignArgs};

/// The format tag of a records file.
pub const FORMAT: &str = "parafoil-montecarlo-records/2";

/// Largest records file read: 100,000 runs at ~350 bytes each, and the scenario, with room.
const MAX_RECORDS_BYTES: usize = 64 << 20;

/// Environment variables that carry the shard index for `--shard auto/N`, first found wins:
/// GNU parallel (set it in the command: `PARAFOIL_SHARD_INDEX={}`), a Slurm job array (less
/// `SLURM_ARRAY_TASK_MIN`, so `--array=1-8` works too), a Kubernetes Indexed Job.
pub const INDEX_VARIABLES: [&str; 3] = [
    "PARAFOIL_SHARD_INDEX",
    "SLURM_ARRAY_TASK_ID",
    "JOB_COMPLETION_INDEX",
];

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RecordsFile {
    format: String,
    /// The scenario document, verbatim.
    scenario: String,
    args: CampaignArgs,
    shard: Shard,
    /// Runs in the whole campaign.
    runs: usize,
    campaign: u64,
    results: Vec<FileRun>,
    failures: Vec<RunFailure>,
}

/// [`RunResult`] with exact, NaN-safe floats.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileRun {
    run: usize,
    seed: u64,
    #[serde(with = "exact")]
    north_m: f64,
    #[serde(with = "exact")]
    east_m: f64,
    #[serde(with = "exact")]
    miss_m: f64,
    #[serde(with = "exact")]
    heading_error_deg: f64,
    #[serde(with = "exact")]
    touchdown_horizontal_mps: f64,
    #[serde(with = "exact")]
    touchdown_vertical_mps: f64,
    #[serde(with = "exact")]
    bank_travel_deg: f64,
    #[serde(with = "exact")]
    brake_travel: f64,
    #[serde(with = "exact")]
    release_margin: f64,
    wind_index: usize,
    failed: bool,
}

impl From<&RunResult> for FileRun {
    fn from(r: &RunResult) -> Self {
        Self {
            run: r.run,
            seed: r.seed,
            north_m: r.north_m,
            east_m: r.east_m,
            miss_m: r.miss_m,
            heading_error_deg: r.heading_error_deg,
            touchdown_horizontal_mps: r.touchdown_horizontal_mps,
            touchdown_vertical_mps: r.touchdown_vertical_mps,
            bank_travel_deg: r.bank_travel_deg,
            brake_travel: r.brake_travel,
            release_margin: r.release_margin,
            wind_index: r.wind_index,
            failed: r.failed,
        }
    }
}

impl From<&FileRun> for RunResult {
    fn from(r: &FileRun) -> Self {
        Self {
            run: r.run,
            seed: r.seed,
            north_m: r.north_m,
            east_m: r.east_m,
            miss_m: r.miss_m,
            heading_error_deg: r.heading_error_deg,
            touchdown_horizontal_mps: r.touchdown_horizontal_mps,
            touchdown_vertical_mps: r.touchdown_vertical_mps,
            bank_travel_deg: r.bank_travel_deg,
            brake_travel: r.brake_travel,
            release_margin: r.release_margin,
            wind_index: r.wind_index,
            failed: r.failed,
        }
    }
}

/// f64 as its shortest round-trip text (`{:?}`), parsed back exactly.
mod exact {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&format!("{v:?}"))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        let text = String::deserialize(d)?;
        text.parse::<f64>()
            .map_err(|_| serde::de::Error::custom(format!("not a number: {text:?}")))
    }
}

/// `K/N` or `auto/N` (K from [`INDEX_VARIABLES`]).
pub fn parse_shard(text: &str) -> Result<Shard, Error> {
    let bad = |why: String| invalid("--shard", why);
    let (k, n) = text
        .split_once('/')
        .ok_or_else(|| bad(format!("expected K/N or auto/N, got {text:?}")))?;
    let count: usize = n
        .trim()
        .parse()
        .map_err(|_| bad(format!("N must be a whole number, got {n:?}")))?;
    if !(1..=MAX_SHARDS).contains(&count) {
        return Err(bad(format!("N must be 1 to {MAX_SHARDS}, got {count}")));
    }
    let index = if k.trim() == "auto" {
        index_from_environment()?
    } else {
        k.trim()
            .parse()
            .map_err(|_| bad(format!("K must be a whole number or auto, got {k:?}")))?
    };
    if index >= count {
        return Err(bad(format!("K must be below N ({count}), got {index}")));
    }
    Ok(Shard { index, count })
}

fn index_from_environment() -> Result<usize, Error> {
    for name in INDEX_VARIABLES {
        let Ok(value) = std::env::var(name) else {
            continue;
        };
        let parse = |v: &str, var: &str| {
            v.trim().parse::<usize>().map_err(|_| {
                invalid(
                    "--shard",
                    format!("auto: {var} must be a whole number, got {v:?}"),
                )
            })
        };
        let mut index = parse(&value, name)?;
        if name == "SLURM_ARRAY_TASK_ID" {
            if let Ok(min) = std::env::var("SLURM_ARRAY_TASK_MIN") {
                let min = parse(&min, "SLURM_ARRAY_TASK_MIN")?;
                index = index.checked_sub(min).ok_or_else(|| {
                    invalid(
                        "--shard",
                        format!(
                            "auto: SLURM_ARRAY_TASK_ID {index} is below SLURM_ARRAY_TASK_MIN {min}"
                        ),
                    )
                })?;
            }
        }
        return Ok(index);
    }
    Err(invalid(
        "--shard",
        format!("auto: none of {} is set", INDEX_VARIABLES.join(", ")),
    ))
}

/// "runs 2, 6, 10, …, 38 (10 runs)": the runs of shard `index` of `count` in a campaign of `runs`.
pub fn shard_run_list(index: usize, count: usize, runs: usize) -> String {
    let list: Vec<usize> = (index..runs).step_by(count).collect();
    let shown = |v: &[usize]| {
        v.iter()
            .map(|r| r.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    };
    match list.len() {
        0 => "no runs".into(),
        1 => format!("run {}", list[0]),
        n if n <= 4 => format!("runs {} ({n} runs)", shown(&list)),
        n => format!("runs {}, …, {} ({n} runs)", shown(&list[..3]), list[n - 1]),
    }
}

/// What every merge checks of its shard files, campaigns and studies alike: one shard count, no
/// index twice, each file holding exactly its shard's items (runs or soundings), none missing.
pub struct ShardSet<'a> {
    first: &'a Path,
    count: usize,
    total: usize,
    /// How the items are called in messages: "run" or "sounding".
    item: &'static str,
    seen: BTreeMap<usize, &'a Path>,
}

impl<'a> ShardSet<'a> {
    /// A set of `count` shards over `total` items, the first read from `first`.
    pub fn new(first: &'a Path, count: usize, total: usize, item: &'static str) -> Self {
        Self {
            first,
            count,
            total,
            item,
            seen: BTreeMap::new(),
        }
    }

    /// "runs 2, 6, …" (or "soundings …") of shard `index` of `count`.
    pub fn list(&self, index: usize, count: usize) -> String {
        let runs = shard_run_list(index, count, self.total);
        if self.item == "run" {
            runs
        } else {
            runs.replace("run", self.item)
        }
    }

    /// Checks the file at `path`, shard `shard`, whose records hold `items` (each record's run or
    /// sounding index, in order) under `field`; errors name the file and the items.
    pub fn check(
        &mut self,
        path: &'a Path,
        shard: Shard,
        items: &[usize],
        field: &str,
    ) -> Result<(), Error> {
        let name = |p: &Path| p.display().to_string();
        let Shard { index, count } = shard;
        let its = self.list(index, count);
        if count != self.count {
            return Err(invalid(
                "records.shard.count",
                format!(
                    "{}: shard {index}/{count} ({its}), but {} is a shard of {}",
                    name(path),
                    name(self.first),
                    self.count
                ),
            ));
        }
        if let Some(earlier) = self.seen.get(&index) {
            return Err(invalid(
                "records.shard.index",
                format!(
                    "{} repeats shard {index}/{count} of {} ({its})",
                    name(path),
                    name(earlier)
                ),
            ));
        }
        let expected = (index..self.total).step_by(count);
        if items.len() != expected.len() || items.iter().zip(expected).any(|(&r, e)| r != e) {
            return Err(invalid(
                field,
                format!(
                    "{}: shard {index}/{count} must hold {its}, it holds {} records",
                    name(path),
                    items.len()
                ),
            ));
        }
        self.seen.insert(index, path);
        Ok(())
    }

    /// Every shard given once: the missing ones named with their items.
    pub fn check_complete(&self) -> Result<(), Error> {
        let count = self.count;
        let missing: Vec<String> = (0..count)
            .filter(|i| !self.seen.contains_key(i))
            .map(|i| format!("shard {i}/{count} ({})", self.list(i, count)))
            .collect();
        if missing.is_empty() {
            return Ok(());
        }
        Err(invalid(
            "FILES",
            format!(
                "missing {}: none of the {} files given holds it",
                missing.join("; "),
                self.seen.len()
            ),
        ))
    }
}

/// Writes this shard's records to `path` (through a temporary file and a rename, so that an
/// interrupted shard leaves no half file that a resumed run would take for done).
pub fn write_records(
    path: &Path,
    scenario: &str,
    args: &CampaignArgs,
    campaign: &Campaign,
) -> Result<(), Error> {
    let file = RecordsFile {
        format: FORMAT.into(),
        scenario: scenario.into(),
        args: args.clone(),
        shard: campaign.shard(),
        runs: campaign.spec().runs,
        campaign: campaign.fingerprint(),
        results: campaign.results().iter().map(FileRun::from).collect(),
        failures: campaign.failures().to_vec(),
    };
    let text = serde_json::to_string(&file).map_err(|e| invalid("--records", e.to_string()))?;
    write_atomically(path, &text)
}

/// Writes `text` and a line break to `path` through `path.part` and a rename.
pub fn write_atomically(path: &Path, text: &str) -> Result<(), Error> {
    let fail = |e: std::io::Error| invalid("--records", format!("{}: {e}", path.display()));
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".part");
    let tmp = PathBuf::from(tmp);
    std::fs::write(&tmp, format!("{text}\n")).map_err(fail)?;
    std::fs::rename(&tmp, path).map_err(fail)
}

/// Whether `path` already holds this shard's complete records of this campaign (a resumed
/// array job skips it). Anything else (no file, another campaign or shard, unreadable) is not
/// done, and the shard is flown and the file rewritten.
pub fn already_done(path: &Path, campaign: &Campaign) -> bool {
    let Ok(file) = read_records(path) else {
        return false;
    };
    file.campaign == campaign.fingerprint()
        && file.shard == campaign.shard()
        && file.results.len() == campaign.shard_runs()
}

fn read_records(path: &Path) -> Result<RecordsFile, Error> {
    read_tagged(path, FORMAT, |f: &RecordsFile| &f.format)
}

/// Reads a records file of format `format` (`format_of` reads its tag); errors name the file.
pub fn read_tagged<T: serde::de::DeserializeOwned>(
    path: &Path,
    format: &str,
    format_of: impl Fn(&T) -> &str,
) -> Result<T, Error> {
    let text = super::read_text(path, MAX_RECORDS_BYTES, "records")?;
    let file: T = serde_json::from_str(&text)
        .map_err(|e| invalid("records", format!("{}: {e}", path.display())))?;
    let found = format_of(&file);
    if found != format {
        return Err(invalid(
            "records.format",
            format!("{}: expected {format:?}, got {found:?}", path.display()),
        ));
    }
    Ok(file)
}

/// The format tag of a records file (whatever else it holds).
#[derive(Deserialize)]
struct Tag {
    format: String,
}

/// `parafoil merge FILES… [--json | --csv FILE] [--aggregates FILE]`: the report of the
/// campaign, or the output of the study, that the files' shards make up (the first file's format
/// tag says which).
pub fn merge(
    paths: &[PathBuf],
    json: bool,
    csv: Option<PathBuf>,
    aggregates: Option<PathBuf>,
) -> Result<(), Error> {
    let Some(first_path) = paths.first() else {
        return Err(invalid("FILES", "at least one records file is needed"));
    };
    let text = super::read_text(first_path, MAX_RECORDS_BYTES, "records")?;
    let tag: Tag = serde_json::from_str(&text)
        .map_err(|e| invalid("records", format!("{}: {e}", first_path.display())))?;
    if tag.format == super::study::FORMAT {
        let output = if json {
            super::study::Output::Json
        } else {
            super::study::Output::Csv(csv)
        };
        let outputs = super::study::Outputs {
            rows: output,
            aggregates,
        };
        return super::study::merge(paths, outputs);
    }
    if aggregates.is_some() {
        return Err(invalid(
            "--aggregates",
            "a campaign's report has no aggregates; --aggregates is for a study",
        ));
    }
    if csv.is_some() {
        return Err(invalid(
            "--csv",
            "a campaign's report is text or --json; --csv is for a study's rows",
        ));
    }
    merge_campaign(paths, first_path, json)
}

fn merge_campaign(paths: &[PathBuf], first_path: &Path, json: bool) -> Result<(), Error> {
    let first = read_records(first_path)?;
    let mut campaign = build_campaign(&first.scenario, &first.args, true)?;
    let name = |p: &Path| p.display().to_string();
    if campaign.fingerprint() != first.campaign {
        return Err(invalid(
            "records.campaign",
            format!(
                "{}: its scenario and options rebuild campaign {}, not the {} it records \
                 (written by another version of parafoil?)",
                name(first_path),
                campaign.fingerprint(),
                first.campaign
            ),
        ));
    }
    let mut shards = ShardSet::new(first_path, first.shard.count, campaign.spec().runs, "run");
    for (k, path) in paths.iter().enumerate() {
        let file = if k == 0 {
            None
        } else {
            Some(read_records(path)?)
        };
        let file = file.as_ref().unwrap_or(&first);
        let Shard { index, .. } = file.shard;
        let its_runs = shard_run_list(index, file.shard.count, file.runs);
        if file.campaign != campaign.fingerprint() {
            return Err(invalid(
                "records.campaign",
                format!(
                    "{}: shard {index}/{} ({its_runs}) is from another campaign than {} \
                     (fingerprint {} against {}: a different scenario, seed, number of runs or \
                     guidance)",
                    name(path),
                    file.shard.count,
                    name(first_path),
                    file.campaign,
                    campaign.fingerprint()
                ),
            ));
        }
        let items: Vec<usize> = file.results.iter().map(|r| r.run).collect();
        shards.check(path, file.shard, &items, "records.results")?;
        let records = Records {
            campaign: file.campaign,
            results: file.results.iter().map(RunResult::from).collect(),
            failures: file.failures.clone(),
        };
        campaign.merge(&records).map_err(|e| match e {
            Error::InvalidParameter { field, message } => {
                invalid(&field, format!("{}: {message}", name(path)))
            }
            other => other,
        })?;
    }
    shards.check_complete()?;
    print_report(&campaign, json)
}
