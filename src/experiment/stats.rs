//! Statistics of one cell of the paper experiment: everything the table reports about a set of
//! drops, with what each figure leaves out stated next to it.
//!
//! - Miss distances are about the target (not about the mean impact point); CEP50 is therefore
//!   the median miss. Failed runs (no landing) are counted in `failed` and left out of every
//!   landing statistic.
//! - "Max of 100": the paper reports the largest miss of 100 drops. The largest of N > 100 drops is
//!   not comparable (it grows with N), so the runs are cut into consecutive blocks of 100 by run
//!   index (a remainder of fewer than 100 is left out) and the median and the 5–95 % interval of
//!   the blocks' maxima are reported.
//! - Along- and cross-track components are in the landing-heading frame of each drop: x along the
//!   required final heading ψ_f (into the surface wind), y 90° clockwise of it (the paper's frame,
//!   Sec. II.A). Along > 0: landed beyond the target (long); cross > 0: right of the final track.
//! - Percentiles interpolate linearly between order statistics (q·(n − 1)).

use serde::Serialize;

use crate::frames::heading_unit;
use crate::montecarlo::RunResult;

/// Size of a block for the "max of 100" statistic (the paper's 100 drops per case).
pub const BLOCK: usize = 100;

/// Heading error above which a landing counts as off the wind in `share_over_30_deg`, degrees.
pub const HEADING_ERROR_LIMIT_DEG: f64 = 30.0;

/// The quantile the campaign statistics use (one definition for both).
pub use crate::montecarlo::quantile;

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        f64::NAN
    } else {
        v.iter().sum::<f64>() / v.len() as f64
    }
}

/// Mean, median, 90th percentile and maximum of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    /// Mean.
    pub mean: f64,
    /// Median.
    pub median: f64,
    /// 90th percentile.
    pub p90: f64,
    /// Largest value.
    pub max: f64,
}

impl Summary {
    /// Of `values` (NaN everywhere when empty).
    pub fn of(values: Vec<f64>) -> Self {
        let s = sorted(values);
        Self {
            mean: mean(&s),
            median: quantile(&s, 0.5),
            p90: quantile(&s, 0.9),
            max: s.last().copied().unwrap_or(f64::NAN),
        }
    }
}

/// The largest miss of each block of [`BLOCK`] consecutive runs, summarised.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BlockMaxima {
    /// Number of full blocks.
    pub blocks: usize,
    /// Median of the block maxima, m.
    pub median_m: f64,
    /// 5th percentile of the block maxima, m.
    pub p05_m: f64,
    /// 95th percentile of the block maxima, m.
    pub p95_m: f64,
    /// The block maxima in block order, m.
    pub maxima_m: Vec<f64>,
}

impl BlockMaxima {
    /// Of `results` (in run order); `None` unless there are more than [`BLOCK`] runs. A block's
    /// maximum is over its landed runs (failed runs are reported separately).
    pub fn of(results: &[RunResult]) -> Option<Self> {
        if results.len() <= BLOCK {
            return None;
        }
        let maxima_m: Vec<f64> = results
            .chunks_exact(BLOCK)
            .map(|block| {
                block
                    .iter()
                    .filter(|r| !r.failed)
                    .map(|r| r.miss_m)
                    .fold(f64::NAN, f64::max)
            })
            .collect();
        let s = sorted(maxima_m.iter().copied().filter(|m| !m.is_nan()).collect());
        Some(Self {
            blocks: maxima_m.len(),
            median_m: quantile(&s, 0.5),
            p05_m: quantile(&s, 0.05),
            p95_m: quantile(&s, 0.95),
            maxima_m,
        })
    }
}

/// A landing split into the landing-heading frame of its drop, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackSplit {
    /// Along the required final heading (> 0: beyond the target).
    pub along: f64,
    /// Across it (> 0: right of the final track).
    pub cross: f64,
}

/// The landing (north, east) relative to the target in the frame of final heading `psi_f`
/// (radians, clockwise from north).
pub(crate) fn track_split(north: f64, east: f64, psi_f: f64) -> TrackSplit {
    let u = heading_unit(psi_f);
    TrackSplit {
        along: north * u.x + east * u.y,
        cross: -north * u.y + east * u.x,
    }
}

/// One component of the miss (along- or cross-track), m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Component {
    /// Mean (signed: the bias).
    pub mean_m: f64,
    /// Median of the absolute value.
    pub median_abs_m: f64,
    /// 90th percentile of the absolute value.
    pub p90_abs_m: f64,
    /// Largest absolute value.
    pub max_abs_m: f64,
}

impl Component {
    fn of(values: Vec<f64>) -> Self {
        let m = mean(&values);
        let abs = Summary::of(values.iter().map(|v| libm::fabs(*v)).collect());
        Self {
            mean_m: m,
            median_abs_m: abs.median,
            p90_abs_m: abs.p90,
            max_abs_m: abs.max,
        }
    }
}

/// The final-heading error (the paper's objective: land into the wind).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HeadingErrors {
    /// Median |error|, degrees.
    pub median_deg: f64,
    /// 90th percentile, degrees.
    pub p90_deg: f64,
    /// Largest, degrees.
    pub max_deg: f64,
    /// Share of landings with |error| > 30°.
    pub share_over_30_deg: f64,
}

/// The altitude margin η at release (a priori wind, nominal canopy, the planner's τ_360).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReleaseMargins {
    /// Smallest η.
    pub min: f64,
    /// 1st percentile.
    pub p01: f64,
    /// Median.
    pub median: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest η.
    pub max: f64,
    /// Share of releases with η > 5 (energy management first, Sec. IV).
    pub share_above_5: f64,
    /// Share with η < 1 (modified Dubins first).
    pub share_below_1: f64,
    /// Releases with η < 0 (the target out of reach from the start).
    pub unreachable: usize,
}

/// Everything the table reports about one cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellStatistics {
    /// Runs flown.
    pub runs: usize,
    /// Runs that landed (every landing statistic is over these).
    pub landed: usize,
    /// Runs that produced no landing.
    pub failed: usize,
    /// Miss distance about the target, m.
    pub miss_m: Summary,
    /// "Max of 100" over blocks of 100 runs (only when runs > 100).
    pub max_of_100: Option<BlockMaxima>,
    /// Radius about the target holding half the landings (= median miss), m.
    pub cep50_m: f64,
    /// Minimum turn radius (full ψ̇max, reference density) used for the next two, m.
    pub rmin_m: f64,
    /// Share of landings within R_min of the target.
    pub within_rmin: f64,
    /// Share within 2 R_min.
    pub within_2rmin: f64,
    /// Landings outside R_min (the paper's count).
    pub outside_rmin: usize,
    /// Landings outside 2 R_min.
    pub outside_2rmin: usize,
    /// Final-heading error.
    pub heading_error: HeadingErrors,
    /// Along-track miss in the landing-heading frame.
    pub along_track: Component,
    /// Cross-track miss in the landing-heading frame.
    pub cross_track: Component,
    /// Touchdown horizontal (ground) speed, m/s.
    pub touchdown_horizontal_mps: Summary,
    /// Touchdown sink speed, m/s.
    pub touchdown_vertical_mps: Summary,
    /// Travel of the bank command per drop, degrees (control effort: a lower miss bought with a
    /// winch that never rests shows here).
    pub bank_travel_deg: Summary,
    /// Travel of the brake command per drop, fractions of full brake.
    pub brake_travel: Summary,
    /// η at release, over every run (landed or not).
    pub release_eta: ReleaseMargins,
}

impl CellStatistics {
    /// Statistics of `results` (in run order); `final_heading(r)` is the required final heading
    /// of run `r` (radians), `rmin` the canopy's minimum turn radius.
    pub fn of(results: &[RunResult], rmin: f64, final_heading: &dyn Fn(&RunResult) -> f64) -> Self {
        let landed: Vec<&RunResult> = results.iter().filter(|r| !r.failed).collect();
        let n = landed.len();
        let nf = n.max(1) as f64;
        let miss_m = Summary::of(landed.iter().map(|r| r.miss_m).collect());
        let outside = |radius: f64| landed.iter().filter(|r| r.miss_m > radius).count();
        let (outside_rmin, outside_2rmin) = (outside(rmin), outside(2.0 * rmin));
        let heading = Summary::of(landed.iter().map(|r| r.heading_error_deg).collect());
        let splits: Vec<TrackSplit> = landed
            .iter()
            .map(|r| track_split(r.north_m, r.east_m, final_heading(r)))
            .collect();
        let etas = sorted(results.iter().map(|r| r.release_margin).collect());
        let total = results.len().max(1) as f64;
        let share = |f: &dyn Fn(f64) -> bool| etas.iter().filter(|e| f(**e)).count() as f64 / total;
        Self {
            runs: results.len(),
            landed: n,
            failed: results.len() - n,
            cep50_m: miss_m.median,
            miss_m,
            max_of_100: BlockMaxima::of(results),
            rmin_m: rmin,
            within_rmin: (n - outside_rmin) as f64 / nf,
            within_2rmin: (n - outside_2rmin) as f64 / nf,
            outside_rmin,
            outside_2rmin,
            heading_error: HeadingErrors {
                median_deg: heading.median,
                p90_deg: heading.p90,
                max_deg: heading.max,
                share_over_30_deg: landed
                    .iter()
                    .filter(|r| r.heading_error_deg > HEADING_ERROR_LIMIT_DEG)
                    .count() as f64
                    / nf,
            },
            along_track: Component::of(splits.iter().map(|s| s.along).collect()),
            cross_track: Component::of(splits.iter().map(|s| s.cross).collect()),
            touchdown_horizontal_mps: Summary::of(
                landed.iter().map(|r| r.touchdown_horizontal_mps).collect(),
            ),
            touchdown_vertical_mps: Summary::of(
                landed.iter().map(|r| r.touchdown_vertical_mps).collect(),
            ),
            bank_travel_deg: Summary::of(landed.iter().map(|r| r.bank_travel_deg).collect()),
            brake_travel: Summary::of(landed.iter().map(|r| r.brake_travel).collect()),
            release_eta: ReleaseMargins {
                min: etas.first().copied().unwrap_or(f64::NAN),
                p01: quantile(&etas, 0.01),
                median: quantile(&etas, 0.5),
                p99: quantile(&etas, 0.99),
                max: etas.last().copied().unwrap_or(f64::NAN),
                share_above_5: share(&|e| e > 5.0),
                share_below_1: share(&|e| e < 1.0),
                unreachable: etas.iter().filter(|e| **e < 0.0).count(),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::deg_to_rad;

    fn run(i: usize, miss: f64) -> RunResult {
        RunResult {
            run: i,
            seed: i as u64,
            north_m: miss,
            east_m: 0.0,
            miss_m: miss,
            heading_error_deg: 0.0,
            touchdown_horizontal_mps: 5.0,
            touchdown_vertical_mps: 4.0,
            bank_travel_deg: 90.0,
            brake_travel: 0.5,
            release_margin: 2.0,
            wind_index: 0,
            failed: false,
        }
    }

    #[test]
    fn percentiles_interpolate_between_order_statistics() {
        let s = [1.0, 2.0, 3.0, 4.0, 10.0];
        assert_eq!(quantile(&s, 0.0), 1.0);
        assert_eq!(quantile(&s, 0.5), 3.0);
        assert_eq!(quantile(&s, 1.0), 10.0);
        // q(n − 1) = 3.6: 4 + 0.6 · (10 − 4).
        assert!((quantile(&s, 0.9) - 7.6).abs() < 1e-12);
        assert!((quantile(&s, 0.25) - 2.0).abs() < 1e-12);
        assert!(quantile(&[], 0.5).is_nan());
        let sum = Summary::of(vec![10.0, 1.0, 4.0, 2.0, 3.0]);
        assert_eq!((sum.mean, sum.median, sum.max), (4.0, 3.0, 10.0));
    }

    #[test]
    fn max_of_100_is_over_consecutive_blocks() {
        // Miss = run index: block k's maximum is 100k + 99.
        let results: Vec<RunResult> = (0..1050).map(|i| run(i, i as f64)).collect();
        let b = BlockMaxima::of(&results).unwrap();
        assert_eq!(b.blocks, 10); // the last 50 runs are no full block
        assert_eq!(b.maxima_m[0], 99.0);
        assert_eq!(b.maxima_m[9], 999.0);
        assert_eq!(b.median_m, 549.0);
        // 5 % of 9 = 0.45 between 99 and 199; 95 % of 9 = 8.55 between 899 and 999.
        assert!((b.p05_m - 144.0).abs() < 1e-9);
        assert!((b.p95_m - 954.0).abs() < 1e-9);
        assert!(BlockMaxima::of(&results[..100]).is_none());
        // A failed run is left out of its block's maximum.
        let mut r = results.clone();
        r[199].failed = true;
        assert_eq!(BlockMaxima::of(&r).unwrap().maxima_m[1], 198.0);
    }

    #[test]
    fn along_and_cross_track_in_the_landing_heading_frame() {
        // Final heading east: 4 m east of the target is 4 m long, 3 m north is 3 m left.
        let s = track_split(3.0, 4.0, deg_to_rad(90.0));
        assert!((s.along - 4.0).abs() < 1e-12 && (s.cross + 3.0).abs() < 1e-12);
        // Final heading north: east is right of the track.
        let s = track_split(-2.0, 5.0, 0.0);
        assert!((s.along + 2.0).abs() < 1e-12 && (s.cross - 5.0).abs() < 1e-12);
        // Final heading 225° (toward the south-west): a landing to the north-east is short.
        let s = track_split(1.0, 1.0, deg_to_rad(225.0));
        assert!((s.along + libm::sqrt(2.0)).abs() < 1e-12 && s.cross.abs() < 1e-12);
    }

    #[test]
    fn cell_statistics_count_what_they_say() {
        let mut results: Vec<RunResult> = (0..10).map(|i| run(i, 10.0 * i as f64)).collect();
        results[3].failed = true;
        results[4].heading_error_deg = 45.0;
        results[5].release_margin = -0.5;
        results[6].release_margin = 6.0;
        let s = CellStatistics::of(&results, 25.0, &|_| 0.0);
        assert_eq!((s.runs, s.landed, s.failed), (10, 9, 1));
        // Landed misses 0, 10, 20, 40, …, 90: outside 25 m are 40…90 (6), outside 50 m 60…90 (4).
        assert_eq!((s.outside_rmin, s.outside_2rmin), (6, 4));
        assert!((s.within_rmin - 3.0 / 9.0).abs() < 1e-12);
        assert_eq!(s.cep50_m, 50.0);
        assert!((s.heading_error.share_over_30_deg - 1.0 / 9.0).abs() < 1e-12);
        // Heading north, landings north of the target: all along-track, long.
        assert!(s.along_track.mean_m > 0.0 && s.cross_track.max_abs_m == 0.0);
        assert_eq!(s.release_eta.unreachable, 1);
        assert_eq!((s.release_eta.min, s.release_eta.max), (-0.5, 6.0));
        assert!((s.release_eta.share_above_5 - 0.1).abs() < 1e-12);
        assert!(s.max_of_100.is_none());
    }
}
