//! Studies over many soundings (issue 18): the same scenario flown in every sounding of a season
//! (each sounding of each file: Wyoming month pages, IGRA 2 station files, single soundings, the
//! stations of an FB product, the hours of a BUFKIT or Open-Meteo forecast, IEM profiles), one
//! row per sounding with the plan's altitude margin η at the release (eq. 65), whether the target
//! is reachable from it, and a small Monte Carlo's miss statistics (Sec. VI) with what they leave
//! out (failed runs, runs released with η < 0, heading error).
//!
//! Every row is a pure function of (scenario, sounding, campaign specification), so a study split
//! by sounding index over many processes and concatenated is the unsplit study exactly. Rows come
//! as CSV lines (units in the header) and as compact JSON objects (JSON Lines), so that shards
//! carry their rows as text and a merge reproduces the unsplit output byte for byte.
//!
//! Each sounding is prepared from its file's whole text and its index (`pick`): a file of n
//! soundings is parsed n times, which is a few milliseconds per sounding against the drops' cost.
//!
//! With a drop plan in the scenario (`aircraft`, `run_in`) a row also holds the CARP and its
//! window and the probability of reaching the target from the release ([`crate::drop_plan`]).
//! Rows are selected by date and hour ([`TimeFilter`]) and summarised by month of the year and
//! hour of the day ([`aggregates`]), the misses pooled over every landed run of the group.

use core::hash::Hasher;
use serde::Serialize;

use crate::api::{self, Prepared};
use crate::montecarlo::{Campaign, CampaignSpec};
use crate::scenario::wind_source::WindSource;
use crate::scenario::Scenario;

mod season;
pub use season::{aggregates, date_hour, Aggregate, RowSummary, TimeFilter, AGGREGATE_CSV_HEADER};

/// One sounding of a study's input.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudySounding {
    /// 0-based index over the whole study (files in the order given, soundings in file order).
    pub index: usize,
    /// The file it is in, as named to the study.
    pub file: String,
    /// Which sounding of the file (0-based).
    pub pick: usize,
    /// Station as the file names it (`72357 OUN Norman`).
    pub station: String,
    /// Observation time, normalised (`2013-05-20 12:00Z`), empty when the file gives none.
    pub time: String,
}

/// Every sounding of `text` (one entry for single-sounding formats), indexed from `first`;
/// `Err` when the file is not a sounding format at all. When one sounding of a multi-sounding
/// file does not parse (a truncated IGRA 2 file, a damaged page), the listing of the whole file
/// fails; then the soundings are taken one by one (`pick` 0, 1, … until the file has no more),
/// and the one that does not parse still gets its row, with its error ([`study_row`]).
pub fn soundings_of(file: &str, text: &str, first: usize) -> crate::Result<Vec<StudySounding>> {
    use crate::wind::sounding::parse_sounding;
    let entry = |k: usize, station: String, time: Option<String>| StudySounding {
        index: first + k,
        file: file.to_string(),
        pick: k,
        station,
        time: time.unwrap_or_default(),
    };
    let listing = match crate::wind::sounding::list_soundings(text) {
        Ok(list) => {
            return Ok(list
                .into_iter()
                .enumerate()
                .map(|(k, s)| entry(k, s.station.display(), s.time))
                .collect())
        }
        Err(e) => e,
    };
    let mut out = Vec::new();
    // Consecutive soundings that did not parse: a file-level fault would repeat for every pick.
    let mut failed_in_a_row = 0;
    for k in 0..crate::montecarlo::MAX_RUNS {
        match parse_sounding(text, Some(k)) {
            Ok(s) => {
                failed_in_a_row = 0;
                out.push(entry(k, s.station.display(), s.time));
            }
            Err(crate::Error::InvalidParameter { field, .. }) if field == "pick" => break,
            Err(_) if k == 0 => return Err(listing),
            Err(_) => {
                failed_in_a_row += 1;
                if failed_in_a_row > 100 {
                    return Err(listing);
                }
                out.push(entry(k, "unknown station".into(), None));
            }
        }
    }
    Ok(out)
}

/// The result of one sounding.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyRow {
    /// The sounding.
    #[serde(flatten)]
    pub sounding: StudySounding,
    /// `ok`, or the error category ([`crate::Error::category`]) when the sounding could not be
    /// flown at all (then the numbers below are NaN and `runs` 0).
    pub status: String,
    /// Why, when `status` is not `ok`.
    pub error: String,
    /// η at the release with the sounding's wind (a priori, nominal canopy; eq. 65): `plan()`'s,
    /// above the flare height when the guidance flares (`unreachable_at_release` counts eq. 65
    /// to the ground, as the Monte Carlo's `release_margin` does).
    pub eta_release: f64,
    /// η ≥ 0: the target is reachable from the release.
    pub feasible: bool,
    /// Monte Carlo runs flown.
    pub runs: usize,
    /// Runs that landed (the statistics below are over these).
    pub landed: usize,
    /// Runs that failed (no landing).
    pub failed: usize,
    /// Runs whose own release had η < 0.
    pub unreachable_at_release: usize,
    /// Mean miss, m.
    pub miss_mean_m: f64,
    /// Median miss, m.
    pub miss_p50_m: f64,
    /// 90th percentile miss, m.
    pub miss_p90_m: f64,
    /// Radius about the target holding half the landings, m.
    pub cep50_m: f64,
    /// Mean |final-heading error|, degrees.
    pub heading_error_mean_deg: f64,
    /// Probability of reaching the target from the scenario's release (the reach map's
    /// realisations, [`crate::drop_plan::ReachMapJob`]); NaN without `aircraft`.
    pub reach_probability: f64,
    /// CARP on the run-in, m north of the target; NaN without `run_in` or when no point of the
    /// run-in reaches the target with the reserve.
    pub carp_north_m: f64,
    /// CARP, m east.
    pub carp_east_m: f64,
    /// Length of the release window holding the CARP (red − green light), s; NaN as the CARP.
    pub carp_window_s: f64,
    /// Miss distances of the landed runs, m (in run order): what the aggregates pool. Not a
    /// column: the records of a shard carry it.
    #[serde(skip)]
    pub misses_m: Vec<f64>,
}

/// The CSV header: names with their units in brackets (`[1]`: dimensionless).
pub const CSV_HEADER: &str = "index,file,pick,station,time [UTC],status,eta_release [1],feasible,\
runs,landed,failed,unreachable_at_release,miss_mean [m],miss_p50 [m],miss_p90 [m],cep50 [m],\
heading_error_mean [deg],reach_probability [1],carp_north [m],carp_east [m],carp_window [s],\
error";

/// A CSV field, quoted when it holds a comma, a quote or a line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// A number to 3 decimals; empty when it is not finite (no statistic of a sounding not flown).
fn csv_number(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.3}")
    } else {
        String::new()
    }
}

impl StudyRow {
    /// The row as a CSV line (no line break), columns as [`CSV_HEADER`].
    pub fn csv_line(&self) -> String {
        let s = &self.sounding;
        [
            s.index.to_string(),
            csv_field(&s.file),
            s.pick.to_string(),
            csv_field(&s.station),
            csv_field(&s.time),
            csv_field(&self.status),
            csv_number(self.eta_release),
            self.feasible.to_string(),
            self.runs.to_string(),
            self.landed.to_string(),
            self.failed.to_string(),
            self.unreachable_at_release.to_string(),
            csv_number(self.miss_mean_m),
            csv_number(self.miss_p50_m),
            csv_number(self.miss_p90_m),
            csv_number(self.cep50_m),
            csv_number(self.heading_error_mean_deg),
            csv_number(self.reach_probability),
            csv_number(self.carp_north_m),
            csv_number(self.carp_east_m),
            csv_number(self.carp_window_s),
            csv_field(&self.error),
        ]
        .join(",")
    }

    /// The row as one compact JSON object (a line of JSON Lines; NaN as `null`).
    pub fn json_line(&self) -> String {
        // Serialising this plain struct cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }

    fn not_flown(sounding: &StudySounding, error: &crate::Error) -> Self {
        Self {
            sounding: sounding.clone(),
            status: error.category().to_string(),
            error: error.to_string(),
            eta_release: f64::NAN,
            feasible: false,
            runs: 0,
            landed: 0,
            failed: 0,
            unreachable_at_release: 0,
            miss_mean_m: f64::NAN,
            miss_p50_m: f64::NAN,
            miss_p90_m: f64::NAN,
            cep50_m: f64::NAN,
            heading_error_mean_deg: f64::NAN,
            reach_probability: f64::NAN,
            carp_north_m: f64::NAN,
            carp_east_m: f64::NAN,
            carp_window_s: f64::NAN,
            misses_m: Vec::new(),
        }
    }
}

/// Flies `base` in sounding `sounding` of `text` (the file's whole text): the plan's η at the
/// release and a campaign of `spec` (sequential; a study runs soundings in parallel). A sounding
/// that does not prepare or plan gives a row with its error, never an `Err`: one bad sounding of
/// a season does not stop the study.
pub fn study_row(
    base: &Scenario,
    text: &str,
    sounding: &StudySounding,
    spec: CampaignSpec,
) -> StudyRow {
    let mut scenario = base.clone();
    scenario.wind = WindSource::Sounding {
        text: text.to_string(),
        pick: Some(sounding.pick),
        ground_elevation_m: None,
        station: None,
        time: None,
    };
    let flown = Prepared::new(scenario).and_then(|prepared| {
        let plan = api::plan(&prepared)?;
        let drop_plan = drop_plan_of(&prepared)?;
        let mut campaign = Campaign::new(prepared, spec)?;
        campaign.step(spec.runs);
        Ok((plan, drop_plan, campaign))
    });
    let (plan, drop_plan, campaign) = match flown {
        Ok(f) => f,
        Err(e) => return StudyRow::not_flown(sounding, &e),
    };
    let s = campaign.statistics();
    let misses_m = campaign
        .results()
        .iter()
        .filter(|r| !r.failed)
        .map(|r| r.miss_m)
        .collect();
    StudyRow {
        sounding: sounding.clone(),
        status: "ok".into(),
        error: String::new(),
        eta_release: plan.altitude_margin,
        feasible: plan.reachable,
        runs: spec.runs,
        landed: s.runs,
        failed: s.failed_runs,
        unreachable_at_release: s.unreachable_runs,
        miss_mean_m: s.miss_mean_m,
        miss_p50_m: s.miss_median_m,
        miss_p90_m: s.miss_p90_m,
        cep50_m: s.cep50_m,
        heading_error_mean_deg: s.heading_error_mean_deg,
        reach_probability: drop_plan.reach_probability,
        carp_north_m: drop_plan.carp[0],
        carp_east_m: drop_plan.carp[1],
        carp_window_s: drop_plan.carp[2],
        misses_m,
    }
}

/// The drop-plan columns of a row: probability of reach at the release, CARP north/east and its
/// window's length (NaN where the scenario has no `aircraft` / `run_in`, or no CARP).
struct DropPlanColumns {
    reach_probability: f64,
    carp: [f64; 3],
}

fn drop_plan_of(prepared: &Prepared) -> crate::Result<DropPlanColumns> {
    let s = &prepared.scenario;
    let reach_probability = if s.aircraft.is_some() {
        let job = crate::drop_plan::ReachMapJob::new(prepared, None)?;
        job.probability_at(glam::DVec2::new(s.release.north_m, s.release.east_m))
    } else {
        f64::NAN
    };
    let mut carp = [f64::NAN; 3];
    if s.run_in.is_some() {
        let out = crate::drop_plan::carp(prepared)?;
        if let Some(c) = out.carp {
            carp[0] = c.point.north_m;
            carp[1] = c.point.east_m;
            // The window holding the CARP (the CARP lies in one by construction).
            let t = c.point.time_s;
            if let Some(w) = out
                .windows
                .iter()
                .find(|w| w.green.point.time_s <= t && t <= w.red.point.time_s)
            {
                carp[2] = w.duration_s;
            }
        }
    }
    Ok(DropPlanColumns {
        reach_probability,
        carp,
    })
}

/// FNV-1a over the given parts (each length-prefixed), masked to 53 bits: what tells one
/// study's shards from another's (scenario, options, every input file's name and bytes).
pub fn fingerprint<'a>(parts: impl IntoIterator<Item = &'a [u8]>) -> u64 {
    let mut h = crate::random::Fnv1a::default();
    for p in parts {
        h.write(&(p.len() as u64).to_le_bytes());
        h.write(p);
    }
    h.finish() & crate::random::SEED_MASK
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_are_quoted_and_numbers_blank_when_not_finite() {
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_number(f64::NAN), "");
        assert_eq!(csv_number(1.23456), "1.235");
        assert_eq!(CSV_HEADER.split(',').count(), 22);
    }
}
