//! Monte Carlo campaigns (paper Sec. VI, Figs. 10–15): many drops of one scenario with dispersed
//! initial position and heading, mass, C_L and C_D, wind error and navigation errors, every run
//! reproducible from (campaign seed, run index). Natively runs in parallel; in a browser in chunks
//! ([`Campaign::step`]) so a Web Worker can report progress and stop.

use glam::DVec2;
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use serde::{Deserialize, Serialize};

use crate::api::{truth_setup, Prepared, TruthErrors};
use crate::error::{invalid, Result};
use crate::frames::{heading_from_deg, rad_to_deg, wrap_pi};
use crate::guidance::select::Guidance;
use crate::planning::dubins::{self, Config};
use crate::random::{run_seed, standard_normal};
use crate::sim::drop::{fly, FlightRecord};
use crate::sim::truth::TruthFactors;
use crate::wind::profile::WindProfile;

mod statistics;

pub use crate::scenario::campaign::{CampaignDoc, CampaignSpec, MAX_RUNS};
/// The release dispersion is part of the campaign document ([`crate::scenario::dispersion`]);
/// re-exported here, where it was first written.
pub use crate::scenario::dispersion::{self, DrawnStart, LegacyRelease, ReleaseDispersion};
pub use statistics::{quantile, Statistics};

/// One drop of a campaign.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct RunResult {
    /// Run index.
    pub run: usize,
    /// Seed that reproduces this run (with the campaign's scenario).
    pub seed: u64,
    /// Landing point, m north of the target.
    pub north_m: f64,
    /// Landing point, m east of the target.
    pub east_m: f64,
    /// Miss distance, m.
    pub miss_m: f64,
    /// |final heading − required heading|, degrees.
    pub heading_error_deg: f64,
    /// Touchdown horizontal (ground) speed, m/s.
    #[serde(alias = "touchdown_horizontal_ms")]
    pub touchdown_horizontal_mps: f64,
    /// Touchdown sink speed, m/s.
    #[serde(alias = "touchdown_vertical_ms")]
    pub touchdown_vertical_mps: f64,
    /// Travel of the bank command over the flight, degrees (the control effort a miss does not
    /// show; `sim::drop::DropOutcome::bank_travel`).
    pub bank_travel_deg: f64,
    /// Travel of the brake command over the flight, fractions of full brake.
    pub brake_travel: f64,
    /// Altitude margin at release (a priori wind, nominal canopy).
    pub release_margin: f64,
    /// Index of the wind profile used (into the campaign's set).
    pub wind_index: usize,
    /// Whether the run failed (no landing: see `Campaign::failures`).
    pub failed: bool,
}

/// The scenario of one run, fully drawn.
#[derive(Debug, Clone)]
pub struct RunDraw {
    /// Seed of this run.
    pub seed: u64,
    /// Release point (north, east), m.
    pub release: DVec2,
    /// Release heading, degrees.
    pub heading_deg: f64,
    /// Truth dispersions.
    pub dispersions: TruthFactors,
    /// Which wind profile.
    pub wind_index: usize,
    /// Seed of the truth simulation (wind error, navigation errors).
    pub truth_seed: u64,
}

/// A campaign: the base scenario, its wind set and the results so far.
#[derive(Debug, Clone)]
pub struct Campaign {
    prepared: Prepared,
    spec: CampaignSpec,
    winds: Vec<WindProfile>,
    /// Results held (this shard's and merged ones), in run order.
    results: Vec<RunResult>,
    failures: Vec<RunFailure>,
    shard: Shard,
    /// Runs of this shard flown so far.
    flown: usize,
    /// See [`Records::campaign`].
    fingerprint: u64,
    /// Flies nothing, only merges shards' records ([`Campaign::collector`]).
    collecting: bool,
}

/// Which runs a campaign flies: runs `index`, `index + count`, … (every run when `count` = 1).
/// Several shards of one campaign, in as many Web Workers, fly it in parallel; one of them then
/// [`Campaign::merge`]s the others' results. Runs are pure functions of (seed, run index), so
/// the merged campaign is the unsharded one exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// This shard, 0 ≤ index < count.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

/// Most shards a campaign may be split into.
pub const MAX_SHARDS: usize = 256;

/// The results of one shard, to hand to another shard's [`Campaign::merge`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[cfg_attr(feature = "ts", tsify(rename = "CampaignRecords"))]
#[serde(deny_unknown_fields)]
pub struct Records {
    /// Fingerprint of the campaign (scenario, specification and winds; 53 bits, so that it is
    /// exact as a JS number): [`Campaign::merge`] refuses another campaign's records.
    pub campaign: u64,
    /// Per-run results, in run order.
    pub results: Vec<RunResult>,
    /// Runs that produced no landing, with the reason.
    pub failures: Vec<RunFailure>,
}

/// A run that produced no landing.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
#[serde(deny_unknown_fields)]
pub struct RunFailure {
    /// Run index.
    pub run: usize,
    /// The error's category ([`crate::Error::reason`]: `no-touchdown`, `diverged`,
    /// `impossible-state`, `non-finite-command`, `planning`, `invalid-parameter`, …), what
    /// [`Statistics::failures_by_reason`] counts.
    #[serde(default = "unknown_reason")]
    pub reason: String,
    /// Why, in full.
    pub error: String,
}

fn unknown_reason() -> String {
    "unknown".into()
}

impl RunFailure {
    fn of(run: usize, error: &crate::Error) -> Self {
        Self {
            run,
            reason: error.category().into(),
            error: error.to_string(),
        }
    }
}

/// Progress of a chunked campaign.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct Progress {
    /// Runs done.
    pub done: usize,
    /// Runs in all.
    pub total: usize,
    /// All done.
    pub finished: bool,
}

impl Campaign {
    /// A campaign of `spec` over the scenario's own wind.
    pub fn new(prepared: Prepared, spec: CampaignSpec) -> Result<Self> {
        let wind = prepared.wind.clone();
        Self::with_winds(prepared, spec, vec![wind])
    }

    /// A campaign whose runs draw their wind at random from `winds` (each already capped).
    pub(crate) fn with_winds(
        prepared: Prepared,
        spec: CampaignSpec,
        winds: Vec<WindProfile>,
    ) -> Result<Self> {
        spec.validate()?;
        if winds.is_empty() {
            return Err(invalid(
                "campaign.winds",
                "at least one wind profile is needed",
            ));
        }
        let fingerprint = campaign_fingerprint(&prepared, &spec, &winds);
        Ok(Self {
            results: Vec::with_capacity(spec.runs),
            failures: Vec::new(),
            prepared,
            spec,
            winds,
            shard: Shard { index: 0, count: 1 },
            flown: 0,
            fingerprint,
            collecting: false,
        })
    }

    /// A campaign over the scenario's own wind that flies no run itself and takes every shard's
    /// records through [`Campaign::merge`] (what `parafoil merge` builds): once every run is
    /// merged, it is the unsplit campaign exactly.
    pub fn collector(prepared: Prepared, spec: CampaignSpec) -> Result<Self> {
        let mut c = Self::new(prepared, spec)?;
        c.collecting = true;
        Ok(c)
    }

    /// The campaign's fingerprint ([`Records::campaign`]).
    pub fn fingerprint(&self) -> u64 {
        self.fingerprint
    }

    /// Flies only `shard`'s runs from now on. Must come before the first run.
    pub fn set_shard(&mut self, shard: Shard) -> Result<()> {
        if !(1..=MAX_SHARDS).contains(&shard.count) {
            return Err(invalid(
                "shard.count",
                format!("must be 1 to {MAX_SHARDS}, got {}", shard.count),
            ));
        }
        if shard.index >= shard.count {
            return Err(invalid(
                "shard.index",
                format!(
                    "must be below shard.count ({}), got {}",
                    shard.count, shard.index
                ),
            ));
        }
        if self.flown > 0 || !self.results.is_empty() {
            return Err(invalid(
                "shard",
                "must be chosen before the campaign's first run",
            ));
        }
        self.shard = shard;
        Ok(())
    }

    /// This campaign's shard.
    pub fn shard(&self) -> Shard {
        self.shard
    }

    /// Number of runs in this campaign's shard.
    pub fn shard_runs(&self) -> usize {
        if self.collecting {
            return 0;
        }
        let Shard { index, count } = self.shard;
        (self.spec.runs.saturating_sub(index)).div_ceil(count)
    }

    /// The run index of this shard's `k`-th run.
    fn shard_run(&self, k: usize) -> usize {
        self.shard.index + k * self.shard.count
    }

    /// This shard's results and failures (what another shard's [`Campaign::merge`] takes).
    pub fn records(&self) -> Records {
        Records {
            campaign: self.fingerprint,
            results: self.results.clone(),
            failures: self.failures.clone(),
        }
    }

    /// Adds the results of another shard of the same campaign. Every record is checked against
    /// this campaign: the campaign fingerprint (scenario, specification and winds), each run in
    /// range, not one of this shard's own runs (it flies those itself), not held already and
    /// not repeated, drawn with the seed this campaign draws for it, its wind index, finite
    /// landings for runs that landed, and exactly one failure entry per failed run. Nothing is
    /// added when a record is at fault; the error names it (`records.results[i].…`).
    pub fn merge(&mut self, records: &Records) -> Result<()> {
        if records.campaign != self.fingerprint {
            return Err(invalid(
                "records.campaign",
                format!(
                    "these records come from another campaign (fingerprint {}, this campaign {})",
                    records.campaign, self.fingerprint
                ),
            ));
        }
        let Shard { index, count } = self.shard;
        for (i, r) in records.results.iter().enumerate() {
            let at = |field: &str| format!("records.results[{i}].{field}");
            if r.run >= self.spec.runs {
                return Err(invalid(
                    &at("run"),
                    format!(
                        "must be below the campaign's {} runs, got {}",
                        self.spec.runs, r.run
                    ),
                ));
            }
            if !self.collecting && r.run % count == index {
                return Err(invalid(
                    &at("run"),
                    format!(
                        "run {} belongs to this campaign's own shard ({index} of {count}), which \
                         flies it itself",
                        r.run
                    ),
                ));
            }
            if self.holds(r.run) {
                return Err(invalid(
                    &at("run"),
                    format!("run {} is already held", r.run),
                ));
            }
            let seed = run_seed(self.spec.seed, r.run as u64);
            if r.seed != seed {
                return Err(invalid(
                    &at("seed"),
                    format!(
                        "this campaign draws run {} with seed {seed}, got {}",
                        r.run, r.seed
                    ),
                ));
            }
            if r.wind_index >= self.winds.len() {
                return Err(invalid(
                    &at("wind_index"),
                    format!("must be below {}, got {}", self.winds.len(), r.wind_index),
                ));
            }
            if !r.failed {
                for (field, value) in [
                    ("north_m", r.north_m),
                    ("east_m", r.east_m),
                    ("miss_m", r.miss_m),
                    ("heading_error_deg", r.heading_error_deg),
                    ("touchdown_horizontal_mps", r.touchdown_horizontal_mps),
                    ("touchdown_vertical_mps", r.touchdown_vertical_mps),
                    ("bank_travel_deg", r.bank_travel_deg),
                    ("brake_travel", r.brake_travel),
                ] {
                    if !value.is_finite() {
                        return Err(invalid(
                            &at(field),
                            format!("must be finite for a run that landed, got {value}"),
                        ));
                    }
                }
            }
        }
        // Repeated runs, and failures against failed runs, by sorted scans (merging 100,000
        // runs stays linear-logarithmic).
        let mut runs: Vec<usize> = records.results.iter().map(|r| r.run).collect();
        runs.sort_unstable();
        if let Some(w) = runs.windows(2).find(|w| w[0] == w[1]) {
            return Err(invalid(
                "records.results",
                format!("run {} appears more than once", w[0]),
            ));
        }
        let mut failed: Vec<usize> = records
            .results
            .iter()
            .filter(|r| r.failed)
            .map(|r| r.run)
            .collect();
        failed.sort_unstable();
        let mut reported: Vec<usize> = Vec::with_capacity(records.failures.len());
        for (i, f) in records.failures.iter().enumerate() {
            if failed.binary_search(&f.run).is_err() {
                return Err(invalid(
                    &format!("records.failures[{i}].run"),
                    format!("run {} is not a failed run of these records", f.run),
                ));
            }
            reported.push(f.run);
        }
        reported.sort_unstable();
        if let Some(w) = reported.windows(2).find(|w| w[0] == w[1]) {
            return Err(invalid(
                "records.failures",
                format!("run {} has more than one failure entry", w[0]),
            ));
        }
        if let Some(run) = failed.iter().find(|r| reported.binary_search(r).is_err()) {
            return Err(invalid(
                "records.failures",
                format!("run {run} failed but has no failure entry"),
            ));
        }
        self.results.extend_from_slice(&records.results);
        self.results.sort_by_key(|r| r.run);
        self.failures.extend(records.failures.iter().cloned());
        self.failures.sort_by_key(|f| f.run);
        Ok(())
    }

    /// Whether run `run`'s result is held (results are in run order).
    fn holds(&self, run: usize) -> bool {
        self.results.binary_search_by_key(&run, |r| r.run).is_ok()
    }

    /// The campaign's specification.
    pub fn spec(&self) -> &CampaignSpec {
        &self.spec
    }

    /// The prepared base scenario.
    pub fn prepared(&self) -> &Prepared {
        &self.prepared
    }

    /// The wind profiles the runs draw from.
    pub fn winds(&self) -> &[WindProfile] {
        &self.winds
    }

    /// Draws run `run`: a pure function of (campaign seed, run index).
    pub fn draw(&self, run: usize) -> RunDraw {
        let seed = run_seed(self.spec.seed, run as u64);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let wind_index = if self.winds.len() > 1 {
            (rng.next_u64() % self.winds.len() as u64) as usize
        } else {
            0
        };
        let r = &self.prepared.scenario.release;
        let (start, heading_deg) = self.spec.release_dispersion.draw(
            &mut rng,
            DVec2::new(r.north_m, r.east_m),
            r.heading_deg,
        );
        let release = match start {
            DrawnStart::Ground(p) => p,
            // Uniform in the wind-fixed frame (Sec. VI): back to the ground with this run's wind.
            DrawnStart::WindFixed(p) => {
                crate::wind::drift::DriftTable::new(&self.winds[wind_index], &self.prepared.canopy)
                    .to_ground(p, r.altitude_agl_m)
            }
        };
        let mut factor = |sigma: f64| (1.0 + sigma * standard_normal(&mut rng)).clamp(0.5, 1.5);
        let dispersions = TruthFactors {
            mass_factor: factor(self.spec.mass_sigma),
            lift_factor: factor(self.spec.lift_sigma),
            drag_factor: factor(self.spec.drag_sigma),
        };
        RunDraw {
            seed,
            release,
            heading_deg,
            dispersions,
            wind_index,
            truth_seed: rng.next_u64() & crate::random::SEED_MASK,
        }
    }

    /// Flies run `run` (pure: the same run always gives the same result).
    pub(crate) fn run_one(
        &self,
        run: usize,
        record: &mut FlightRecord,
    ) -> (RunResult, Option<crate::Error>) {
        let draw = self.draw(run);
        let wind = &self.winds[draw.wind_index];
        let scenario = &self.prepared.scenario;
        let final_heading = match scenario.final_heading_deg {
            Some(deg) => heading_from_deg(deg),
            None => heading_from_deg(wind.wind_from_at(0.0).0),
        };
        let longitudinal = self
            .spec
            .longitudinal_control
            .unwrap_or(scenario.longitudinal_control);
        let kind = self.spec.guidance.unwrap_or(scenario.guidance);
        let heading = heading_from_deg(draw.heading_deg);
        let mut result = RunResult {
            run,
            seed: draw.seed,
            north_m: f64::NAN,
            east_m: f64::NAN,
            miss_m: f64::NAN,
            heading_error_deg: f64::NAN,
            touchdown_horizontal_mps: f64::NAN,
            touchdown_vertical_mps: f64::NAN,
            bank_travel_deg: f64::NAN,
            brake_travel: f64::NAN,
            release_margin: f64::NAN,
            wind_index: draw.wind_index,
            failed: true,
        };
        let config = crate::api::guidance_config_for(
            &self.prepared,
            wind,
            final_heading,
            kind,
            longitudinal,
        );
        let mut guidance = match Guidance::new(config) {
            Ok(g) => g,
            Err(e) => return (result, Some(e)),
        };
        // With an `aircraft`, the guided flight starts where this run's deployment opens.
        let (start, h0, heading) = match crate::api::canopy_start_for(
            &self.prepared,
            wind,
            draw.release,
            heading,
            self.spec.release_dispersion.random_heading(),
        ) {
            Ok(s) => s,
            Err(e) => return (result, Some(e)),
        };
        result.release_margin =
            release_margin(&self.prepared, wind, final_heading, start, h0, heading);
        let errors = TruthErrors {
            dispersions: draw.dispersions,
            wind_error_fraction: self.spec.wind_error_fraction,
            wind_error_model: self.spec.wind_error_model,
            gust_mps: self.spec.gust_mps,
            navigation: self.spec.navigation,
            seed: draw.truth_seed,
        };
        let setup = truth_setup(
            &self.prepared,
            wind,
            (start, h0, heading),
            &errors,
            longitudinal,
        );
        match fly(&setup, &mut guidance, record) {
            Ok(outcome) => {
                result.north_m = outcome.landing.x;
                result.east_m = outcome.landing.y;
                result.miss_m = outcome.miss_distance;
                result.heading_error_deg =
                    rad_to_deg(libm::fabs(wrap_pi(outcome.final_heading - final_heading)));
                result.touchdown_horizontal_mps = outcome.touchdown_ground_speed;
                result.touchdown_vertical_mps = outcome.touchdown_vertical_speed;
                result.bank_travel_deg = rad_to_deg(outcome.bank_travel);
                result.brake_travel = outcome.brake_travel;
                result.failed = false;
                (result, None)
            }
            Err(e) => (result, Some(e)),
        }
    }

    /// Flies run `run` again, as [`Campaign::step`] flew it, and leaves its flight in `record`
    /// (truth, commands, phase, η, tracking errors): for looking at one drop of a campaign over
    /// many winds, which [`Campaign::run_scenario`] cannot rebuild as a scenario.
    pub fn replay(&self, run: usize, record: &mut FlightRecord) -> Result<RunResult> {
        if run >= self.spec.runs {
            return Err(invalid(
                "run",
                format!("must be below {}, got {run}", self.spec.runs),
            ));
        }
        match self.run_one(run, record) {
            (_, Some(e)) => Err(e),
            (result, None) => Ok(result),
        }
    }

    /// Runs the shard's next `n` drops (in order) and reports progress.
    pub fn step(&mut self, n: usize) -> Progress {
        let mut record = FlightRecord::new();
        let end = (self.flown + n).min(self.shard_runs());
        for k in self.flown..end {
            let (r, err) = self.run_one(self.shard_run(k), &mut record);
            self.push(r, err);
        }
        self.progress()
    }

    fn push(&mut self, r: RunResult, err: Option<crate::Error>) {
        if let Some(e) = err {
            self.failures.push(RunFailure::of(r.run, &e));
        }
        self.flown += 1;
        // A shard's own runs come in increasing order; merged runs may sit in between.
        match self.results.last() {
            Some(last) if last.run > r.run => {
                let at = self.results.partition_point(|x| x.run < r.run);
                self.results.insert(at, r);
                self.failures.sort_by_key(|f| f.run);
            }
            _ => self.results.push(r),
        }
    }

    /// Runs every remaining drop on `threads` threads (natively; results in run order).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn run_parallel(
        &mut self,
        threads: usize,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<Progress> {
        use rayon::prelude::*;
        use std::sync::atomic::{AtomicUsize, Ordering};
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.max(1))
            .build()
            .map_err(|e| invalid("threads", e.to_string()))?;
        let start = self.flown;
        let done = AtomicUsize::new(start);
        let this = &*self;
        let out: Vec<(RunResult, Option<crate::Error>)> = pool.install(|| {
            // One run per task: run times vary tenfold (replans), and the default split hands
            // a thread long stretches that it cannot share at the end.
            (start..this.shard_runs())
                .into_par_iter()
                .with_max_len(1)
                .map_init(FlightRecord::new, |record, k| {
                    let r = this.run_one(this.shard_run(k), record);
                    progress(done.fetch_add(1, Ordering::Relaxed) + 1);
                    r
                })
                .collect()
        });
        for (r, e) in out {
            self.push(r, e);
        }
        Ok(self.progress())
    }

    /// Progress of this shard (of the whole campaign when it is not split).
    pub fn progress(&self) -> Progress {
        let total = self.shard_runs();
        Progress {
            done: self.flown,
            total,
            finished: self.flown >= total,
        }
    }

    /// Per-run results held so far (this shard's and merged ones), in run order.
    pub fn results(&self) -> &[RunResult] {
        &self.results
    }

    /// Runs that produced no landing, with the reason, in run order.
    pub fn failures(&self) -> &[RunFailure] {
        &self.failures
    }

    /// Statistics of the runs so far (over the landed runs; the failed ones counted by reason).
    pub fn statistics(&self) -> Statistics {
        let mut s = Statistics::of(&self.results, self.prepared.canopy.min_turn_radius());
        for f in &self.failures {
            *s.failures_by_reason.entry(f.reason.clone()).or_insert(0) += 1;
        }
        s
    }
}

/// FNV-1a over the scenario and specification (as JSON) and every wind level's bits, masked to
/// 53 bits: what tells one campaign's records from another's.
fn campaign_fingerprint(prepared: &Prepared, spec: &CampaignSpec, winds: &[WindProfile]) -> u64 {
    use core::hash::Hasher;
    let mut h = crate::random::Fnv1a::default();
    // Serialising these plain data structs cannot fail; an empty string would only weaken the
    // fingerprint, never panic.
    h.write(
        serde_json::to_string(&prepared.scenario)
            .unwrap_or_default()
            .as_bytes(),
    );
    h.write(serde_json::to_string(spec).unwrap_or_default().as_bytes());
    for wind in winds {
        h.write(&wind.ground_elevation().to_bits().to_le_bytes());
        for level in wind.levels() {
            for v in [level.height_agl, level.toward.x, level.toward.y] {
                h.write(&v.to_bits().to_le_bytes());
            }
        }
    }
    h.finish() & crate::random::SEED_MASK
}

/// η at release for a drop (a priori wind, nominal canopy, planning limit): eq. 65 from the
/// release height to the ground whatever the guidance, so that the experiment's η ranges are
/// the paper's (the drop-planning margins count from a flaring guidance's flare height instead,
/// [`crate::model::flare::PlannedFlare::plan_from`]).
pub fn release_margin(
    prepared: &Prepared,
    wind: &WindProfile,
    final_heading: f64,
    release: DVec2,
    height: f64,
    heading: f64,
) -> f64 {
    let frame = crate::frames::PlanningFrame::new(final_heading);
    let drift = crate::wind::drift::DriftTable::new(wind, &prepared.canopy);
    let p = frame.to_planning(drift.to_wind_fixed(release, height));
    let perf = prepared.canopy.performance(wind.density(0.5 * height));
    let start = Config {
        x: p.x,
        y: p.y,
        psi: frame.heading_to_planning(heading),
    };
    dubins::altitude_margin_for(&perf, start, height).map_or(f64::NAN, |m| m.eta)
}

impl Campaign {
    /// The scenario of run `run` as a single drop (release point and heading, truth errors and
    /// seed as drawn), so that [`crate::api::simulate`] replays it exactly. Only for campaigns over
    /// the scenario's own wind (one profile).
    pub fn run_scenario(&self, run: usize) -> Result<crate::scenario::Scenario> {
        if run >= self.spec.runs {
            return Err(invalid(
                "run",
                format!("must be below {}, got {run}", self.spec.runs),
            ));
        }
        if self.winds.len() != 1 {
            return Err(invalid(
                "run",
                "replay needs a campaign over a single wind profile",
            ));
        }
        let d = self.draw(run);
        let mut s = self.prepared.scenario.clone();
        s.release.move_to(d.release.x, d.release.y);
        s.release.heading_deg = d.heading_deg;
        s.errors = crate::scenario::Dispersions {
            navigation: self.spec.navigation,
            wind_error_fraction: self.spec.wind_error_fraction,
            wind_error_model: self.spec.wind_error_model,
            gust_mps: self.spec.gust_mps,
            mass_factor: d.dispersions.mass_factor,
            lift_factor: d.dispersions.lift_factor,
            drag_factor: d.dispersions.drag_factor,
        };
        s.seed = d.truth_seed;
        if let Some(l) = self.spec.longitudinal_control {
            s.longitudinal_control = l;
        }
        if let Some(g) = self.spec.guidance {
            s.guidance = g;
        }
        Ok(s)
    }
}
