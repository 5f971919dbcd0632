//! `parafoil study SCENARIO --winds DIR_OR_FILE… [--from DATE] [--to DATE] [--hours 00,12]
//! [--runs N] [--csv FILE|--json] [--aggregates FILE] [--shard K/N --records FILE]`: the scenario
//! in every sounding of the given files ([`parafoil_planner::study`]), one row per sounding, as
//! CSV (units in the header) or JSON Lines, and the aggregates by month and hour as CSV; sharded
//! by sounding index and merged by `parafoil merge` byte for byte.

use std::path::{Path, PathBuf};

use parafoil_planner::error::invalid;
use parafoil_planner::montecarlo::{CampaignSpec, Shard};
use parafoil_planner::study::{self, RowSummary, StudySounding, TimeFilter, CSV_HEADER};
use parafoil_planner::wind::sounding::MAX_TEXT_BYTES;
use parafoil_planner::Error;

use super::shards::ShardSet;
use serde::{Deserialize, Serialize};

/// The format tag of a study's records file.
pub const FORMAT: &str = "parafoil-study-records/2";

/// Study options that shape the rows (recorded in the fingerprint).
pub struct StudyArgs {
    /// Monte Carlo runs per sounding.
    pub runs: usize,
    /// Campaign seed (default the scenario's, else 1).
    pub seed: Option<u64>,
    /// Which soundings by date and hour.
    pub filter: TimeFilter,
}

/// Where the output goes.
pub enum Output {
    /// CSV on stdout, or in this file.
    Csv(Option<PathBuf>),
    /// JSON Lines on stdout.
    Json,
}

/// The rows' output and, optionally, the aggregates' CSV file.
pub struct Outputs {
    /// The rows.
    pub rows: Output,
    /// The aggregates by month and hour ([`study::aggregates`]) go to this file.
    pub aggregates: Option<PathBuf>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StudyRecords {
    format: String,
    /// Fingerprint of the study (scenario, options, every input file's name and bytes).
    study: u64,
    /// Soundings in the whole study.
    soundings: usize,
    shard: Shard,
    rows: Vec<RowText>,
}

/// One row as its output text (so that a merge reproduces it byte for byte) and what the
/// aggregates need of it.
#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RowText {
    index: usize,
    csv: String,
    json: String,
    summary: RowSummary,
}

/// The files of `--winds`: a directory's files (sorted, `.md` and hidden ones left out), or the
/// file itself.
fn input_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>, Error> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let mut entries: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| invalid("--winds", format!("{}: {e}", p.display())))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| {
                    f.is_file()
                        && f.extension().is_none_or(|x| x != "md")
                        && !f
                            .file_name()
                            .is_some_and(|n| n.to_string_lossy().starts_with('.'))
                })
                .collect();
            entries.sort();
            out.extend(entries);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

/// Runs the study (this shard's soundings) and writes or prints it.
pub fn run(
    scenario_path: &Path,
    winds: &[PathBuf],
    args: &StudyArgs,
    threads: usize,
    sharding: (Option<&str>, Option<&Path>),
    output: Outputs,
) -> Result<(), Error> {
    use rayon::prelude::*;
    let scenario_text = super::read_text(
        scenario_path,
        parafoil_planner::scenario::MAX_SCENARIO_BYTES,
        "scenario",
    )?;
    let base = parafoil_planner::api::Prepared::from_json(&scenario_text)?.scenario;
    let mut spec: CampaignSpec = base.campaign.unwrap_or_default();
    spec.runs = args.runs;
    if let Some(s) = args.seed {
        spec.seed = s;
    }
    spec.validate()?;
    // Every sounding of every file; a file that is not a sounding is named on stderr and left out.
    let spec_json = serde_json::to_string(&spec).unwrap_or_default();
    let mut parts: Vec<Vec<u8>> = vec![
        FORMAT.into(),
        scenario_text.clone().into_bytes(),
        spec_json.into_bytes(),
        args.filter.canonical().into_bytes(),
    ];
    let mut texts: Vec<String> = Vec::new();
    let mut soundings: Vec<(usize, StudySounding)> = Vec::new();
    for path in input_files(winds)? {
        let name = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into(),
        );
        let bytes = super::read_bytes(&path, MAX_TEXT_BYTES, "--winds")?;
        let listed = parafoil_planner::wind::sounding::text::decode(&bytes, "--winds")
            .and_then(|text| Ok((study::soundings_of(&name, &text, soundings.len())?, text)));
        match listed {
            Ok((list, text)) => {
                parts.push(name.into_bytes());
                parts.push(bytes);
                soundings.extend(list.into_iter().map(|s| (texts.len(), s)));
                texts.push(text);
            }
            Err(e) => eprintln!("study: skipped {}: {e}", path.display()),
        }
    }
    if soundings.is_empty() {
        return Err(invalid("--winds", "no soundings in the files given"));
    }
    // The selection by date and hour, then the kept soundings indexed afresh (the shards and the
    // rows' `index` are over what the study flies).
    let listed = soundings.len();
    soundings.retain(|(_, s)| args.filter.admits(&s.time));
    for (k, (_, s)) in soundings.iter_mut().enumerate() {
        s.index = k;
    }
    if listed != soundings.len() {
        eprintln!(
            "study: {} of {listed} soundings kept by --from/--to/--hours (soundings without a \
             time are left out by any selection)",
            soundings.len()
        );
    }
    if soundings.is_empty() {
        return Err(invalid(
            "--from",
            format!("--from/--to/--hours keep none of the {listed} soundings"),
        ));
    }
    let fingerprint = study::fingerprint(parts.iter().map(Vec::as_slice));
    let shard = match sharding {
        (Some(s), Some(_)) => super::shards::parse_shard(s)?,
        (Some(_), None) => {
            return Err(invalid(
                "--records",
                "--shard needs --records FILE, where the shard's rows go",
            ))
        }
        (None, _) => Shard { index: 0, count: 1 },
    };
    let mine: Vec<&(usize, StudySounding)> = soundings
        .iter()
        .filter(|(_, s)| s.index % shard.count == shard.index)
        .collect();
    if let Some(file) = sharding.1 {
        if let Ok(done) = read_records(file) {
            if done.study == fingerprint && done.shard == shard && done.rows.len() == mine.len() {
                eprintln!(
                    "study shard {}/{}: {} already holds its rows (same study); skipped",
                    shard.index,
                    shard.count,
                    file.display()
                );
                return Ok(());
            }
        }
    }
    let bar = super::sim::progress_bar(mine.len() as u64, "soundings");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| invalid("--threads", e.to_string()))?;
    let rows: Vec<RowText> = pool.install(|| {
        mine.par_iter()
            .with_max_len(1)
            .map(|(t, s)| {
                let row = study::study_row(&base, &texts[*t], s, spec);
                bar.inc(1);
                RowText {
                    index: s.index,
                    csv: row.csv_line(),
                    json: row.json_line(),
                    summary: RowSummary::of(&row),
                }
            })
            .collect()
    });
    bar.finish_and_clear();
    eprintln!(
        "study: {} of {} soundings (shard {}/{}), {} runs each",
        rows.len(),
        soundings.len(),
        shard.index,
        shard.count,
        spec.runs
    );
    if let Some(file) = sharding.1 {
        let records = StudyRecords {
            format: FORMAT.into(),
            study: fingerprint,
            soundings: soundings.len(),
            shard,
            rows,
        };
        let text =
            serde_json::to_string(&records).map_err(|e| invalid("--records", e.to_string()))?;
        return super::shards::write_atomically(file, &text);
    }
    emit(&rows, output)
}

/// The rows, CSV (with the header) or JSON Lines, and the aggregates' CSV.
fn emit(rows: &[RowText], outputs: Outputs) -> Result<(), Error> {
    if let Some(file) = &outputs.aggregates {
        let summaries: Vec<RowSummary> = rows.iter().map(|r| r.summary.clone()).collect();
        let mut text = String::from(study::AGGREGATE_CSV_HEADER);
        text.push('\n');
        for a in study::aggregates(&summaries) {
            text.push_str(&a.csv_line());
            text.push('\n');
        }
        std::fs::write(file, text)
            .map_err(|e| invalid("--aggregates", format!("{}: {e}", file.display())))?;
    }
    let output = outputs.rows;
    let mut text = String::new();
    match &output {
        Output::Json => {
            for r in rows {
                text.push_str(&r.json);
                text.push('\n');
            }
        }
        Output::Csv(_) => {
            text.push_str(CSV_HEADER);
            text.push('\n');
            for r in rows {
                text.push_str(&r.csv);
                text.push('\n');
            }
        }
    }
    match output {
        Output::Csv(Some(file)) => std::fs::write(&file, text)
            .map_err(|e| invalid("--csv", format!("{}: {e}", file.display()))),
        _ => {
            use std::io::Write as _;
            let _ = std::io::stdout().lock().write_all(text.as_bytes());
            Ok(())
        }
    }
}

/// Reads a study's records file (errors name it).
pub fn read_records(path: &Path) -> Result<StudyRecords, Error> {
    super::shards::read_tagged(path, FORMAT, |f: &StudyRecords| &f.format)
}

/// "soundings 2, 6, 10, …" of shard `index` of `count` over `n` soundings.
fn shard_list(index: usize, count: usize, n: usize) -> String {
    ShardSet::new(Path::new(""), count, n, "sounding").list(index, count)
}

/// `parafoil merge` of study shards: the unsplit study's output byte for byte.
pub fn merge(paths: &[PathBuf], output: Outputs) -> Result<(), Error> {
    let name = |p: &Path| p.display().to_string();
    let mut first: Option<(&Path, u64, usize, usize)> = None;
    let mut set: Option<ShardSet> = None;
    let mut rows: Vec<RowText> = Vec::new();
    for path in paths {
        let file = read_records(path)?;
        let Shard { index, count } = file.shard;
        let its = shard_list(index, count, file.soundings);
        let (first_path, study, soundings, shards) =
            *first.get_or_insert((path, file.study, file.soundings, count));
        if file.study != study || file.soundings != soundings {
            return Err(invalid(
                "records.study",
                format!(
                    "{}: shard {index}/{count} ({its}) is from another study than {} \
                     (fingerprint {} against {study}: a different scenario, runs, seed or \
                     sounding files)",
                    name(path),
                    name(first_path),
                    file.study
                ),
            ));
        }
        let set =
            set.get_or_insert_with(|| ShardSet::new(first_path, shards, soundings, "sounding"));
        let items: Vec<usize> = file.rows.iter().map(|r| r.index).collect();
        set.check(path, file.shard, &items, "records.rows")?;
        rows.extend(file.rows);
    }
    let Some(set) = set else {
        return Err(invalid("FILES", "at least one records file is needed"));
    };
    set.check_complete()?;
    rows.sort_by_key(|r| r.index);
    emit(&rows, output)
}
