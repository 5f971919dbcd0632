//! Landing statistics of a campaign ([`Statistics`]): miss distances about the target over the
//! runs that landed, with how many failed.

use serde::Serialize;

use super::RunResult;

/// Landing statistics (miss distances about the target, not about the mean impact point), over
/// the runs that landed; `failed_runs` says how many did not (and `failures_by_reason` why).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(feature = "ts", derive(tsify::Tsify))]
pub struct Statistics {
    /// Runs counted (landed).
    pub runs: usize,
    /// Runs that failed (no landing; not in any figure below).
    pub failed_runs: usize,
    /// Failed runs by [`super::RunFailure::reason`] (filled by [`super::Campaign::statistics`]; empty from
    /// [`Statistics::of`], which sees no reasons).
    #[cfg_attr(feature = "ts", tsify(type = "Record<string, number>"))]
    pub failures_by_reason: std::collections::BTreeMap<String, usize>,
    /// Runs released with η < 0 (target unreachable from the start).
    pub unreachable_runs: usize,
    /// Mean miss, m.
    pub miss_mean_m: f64,
    /// Median miss, m.
    pub miss_median_m: f64,
    /// 90th percentile miss, m.
    pub miss_p90_m: f64,
    /// Largest miss, m.
    pub miss_max_m: f64,
    /// Radius about the target holding 50 % of the landings, m.
    pub cep50_m: f64,
    /// Radius about the target holding 90 % of the landings, m.
    pub cep90_m: f64,
    /// Minimum turn radius used for the next two, m.
    pub rmin_m: f64,
    /// Share of landings within R_min.
    pub within_rmin: f64,
    /// Share within 2 R_min.
    pub within_2rmin: f64,
    /// Mean |final-heading error|, degrees.
    pub heading_error_mean_deg: f64,
    /// Largest |final-heading error|, degrees.
    pub heading_error_max_deg: f64,
    /// Mean touchdown horizontal speed, m/s.
    pub touchdown_horizontal_mean_mps: f64,
    /// Mean touchdown sink speed, m/s.
    pub touchdown_vertical_mean_mps: f64,
    /// Mean travel of the bank command per drop, degrees (control effort).
    pub bank_travel_mean_deg: f64,
    /// Mean travel of the brake command per drop, fractions of full brake.
    pub brake_travel_mean: f64,
    /// Mean landing point (north, east), m.
    pub mean_landing_m: [f64; 2],
    /// Landing covariance [nn, ne, ee], m².
    pub landing_covariance_m2: [f64; 3],
}

/// The `q`-quantile (0 ≤ q ≤ 1) of `sorted` (ascending) by linear interpolation between order
/// statistics; NaN when empty.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let pos = q.clamp(0.0, 1.0) * (sorted.len() - 1) as f64;
    let i = libm::floor(pos) as usize;
    let j = (i + 1).min(sorted.len() - 1);
    sorted[i] + (sorted[j] - sorted[i]) * (pos - i as f64)
}

impl Statistics {
    /// Statistics of `results` with minimum turn radius `rmin`.
    pub fn of(results: &[RunResult], rmin: f64) -> Self {
        let landed: Vec<&RunResult> = results.iter().filter(|r| !r.failed).collect();
        let n = landed.len();
        let mut misses: Vec<f64> = landed.iter().map(|r| r.miss_m).collect();
        misses.sort_by(f64::total_cmp);
        let nf = n.max(1) as f64;
        let mean = |f: &dyn Fn(&RunResult) -> f64| landed.iter().map(|r| f(r)).sum::<f64>() / nf;
        let (q50, q90, max) = if n > 0 {
            (
                quantile(&misses, 0.5),
                quantile(&misses, 0.9),
                misses[n - 1],
            )
        } else {
            (f64::NAN, f64::NAN, f64::NAN)
        };
        let mn = mean(&|r| r.north_m);
        let me = mean(&|r| r.east_m);
        let cov = |f: &dyn Fn(&RunResult) -> f64| {
            if n > 1 {
                landed.iter().map(|r| f(r)).sum::<f64>() / (n - 1) as f64
            } else {
                0.0
            }
        };
        Self {
            runs: n,
            failed_runs: results.len() - n,
            failures_by_reason: Default::default(),
            unreachable_runs: results.iter().filter(|r| r.release_margin < 0.0).count(),
            miss_mean_m: if n > 0 { mean(&|r| r.miss_m) } else { f64::NAN },
            miss_median_m: q50,
            miss_p90_m: q90,
            miss_max_m: max,
            cep50_m: q50,
            cep90_m: q90,
            rmin_m: rmin,
            within_rmin: landed.iter().filter(|r| r.miss_m <= rmin).count() as f64 / nf,
            within_2rmin: landed.iter().filter(|r| r.miss_m <= 2.0 * rmin).count() as f64 / nf,
            heading_error_mean_deg: mean(&|r| r.heading_error_deg),
            heading_error_max_deg: landed
                .iter()
                .map(|r| r.heading_error_deg)
                .fold(0.0, f64::max),
            touchdown_horizontal_mean_mps: mean(&|r| r.touchdown_horizontal_mps),
            touchdown_vertical_mean_mps: mean(&|r| r.touchdown_vertical_mps),
            bank_travel_mean_deg: mean(&|r| r.bank_travel_deg),
            brake_travel_mean: mean(&|r| r.brake_travel),
            mean_landing_m: [mn, me],
            landing_covariance_m2: [
                cov(&|r| (r.north_m - mn) * (r.north_m - mn)),
                cov(&|r| (r.north_m - mn) * (r.east_m - me)),
                cov(&|r| (r.east_m - me) * (r.east_m - me)),
            ],
        }
    }
}
