//! The paper experiment's protocol (Sec. VI), checked on the draws themselves (nothing is flown):
//! the η range at release per canopy, the dispersion σ of each case, the release square in the
//! wind-fixed frame, the heading distribution, and the wind error at the bound. Winds: the
//! sounding set copied into tests/data/soundings (see tests/data/SOURCES.md). Thousands of
//! draws: ignored in debug builds, run by `scripts/test.sh` in its "acceptance gates" stage with
//! `--profile fast`.

mod common;

use parafoil_planner::experiment::{
    self, ExperimentOptions, PaperCase, ReleaseHeights, CASES, DEFAULT_GUIDANCES,
};
use parafoil_planner::frames::{deg_to_rad, heading_from_deg};
use parafoil_planner::montecarlo::{release_margin, Campaign};
use parafoil_planner::scenario::GuidanceKind;
use parafoil_planner::sim::wind_error::WindErrorModel;
use parafoil_planner::wind::drift::DriftTable;
use parafoil_planner::wind::profile::WindProfile;

/// Draws per check: sampling errors below are sized from it.
const DRAWS: usize = 2000;

fn soundings() -> Vec<WindProfile> {
    let winds = common::sounding_profiles();
    assert!(winds.len() >= 30, "{} profiles", winds.len());
    winds
}

fn case(id: &str) -> &'static PaperCase {
    CASES.iter().find(|c| c.id == id).unwrap()
}

fn campaign(id: &str, winds: &[WindProfile], options: &ExperimentOptions) -> Campaign {
    let options = ExperimentOptions {
        runs: DRAWS,
        ..options.clone()
    };
    experiment::case_campaign(case(id), winds, &options, true, GuidanceKind::Paper).unwrap()
}

/// η at release of every draw of the campaign, sorted.
fn release_etas(c: &Campaign) -> Vec<f64> {
    let h = c.prepared().scenario.release.altitude_agl_m;
    let mut etas: Vec<f64> = (0..c.spec().runs)
        .map(|i| {
            let d = c.draw(i);
            let wind = &c.winds()[d.wind_index];
            let psi_f = heading_from_deg(wind.wind_from_at(0.0).0);
            release_margin(
                c.prepared(),
                wind,
                psi_f,
                d.release,
                h,
                heading_from_deg(d.heading_deg),
            )
        })
        .collect();
    etas.sort_by(f64::total_cmp);
    etas
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    experiment::stats::quantile(sorted, q)
}

fn mean_sd(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0);
    (m, libm::sqrt(var))
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "optimised build only: scripts/test.sh runs it with --profile fast"
)]
fn release_eta_spans_the_papers_range_per_canopy() {
    let winds = soundings();
    let options = ExperimentOptions::default();
    assert_eq!(options.release, ReleaseHeights::Eta);
    for (id, height) in [("p1-all", 360.0), ("p2-all", 1000.0)] {
        let c = campaign(id, &winds, &options);
        assert_eq!(c.prepared().scenario.release.altitude_agl_m, height);
        let (lo, hi) = case(id).paper_eta_range();
        let etas = release_etas(&c);
        let inside = etas.iter().filter(|e| (lo..=hi).contains(*e)).count();
        let (p01, p50, p99) = (
            quantile(&etas, 0.01),
            quantile(&etas, 0.5),
            quantile(&etas, 0.99),
        );
        eprintln!(
            "{id}: η {:.2}–{:.2}, 1–99 % {p01:.2}–{p99:.2}, median {p50:.2}, {inside} of {DRAWS} in \
             the paper's {lo}–{hi}",
            etas[0],
            etas[DRAWS - 1]
        );
        // The paper's range holds the bulk of the draws, both ends included: the 1st and 99th
        // percentiles lie inside it and the draws fill it (none unreachable).
        assert!(
            p01 >= lo && p99 <= hi,
            "{id}: {p01}–{p99} outside {lo}–{hi}"
        );
        assert!(inside as f64 >= 0.98 * DRAWS as f64, "{id}: {inside}");
        assert!(etas[0] > 0.0);
        assert!(
            p99 - p01 > 0.6 * (hi - lo),
            "{id}: the draws do not span the range"
        );
    }
    // As stated (600 / 1200 m), Parafoil 1 starts above η = 5 in most drops: the reason for
    // the reading.
    let stated = ExperimentOptions {
        release: ReleaseHeights::Stated,
        ..options
    };
    let etas = release_etas(&campaign("p1-all", &winds, &stated));
    let above = etas.iter().filter(|e| **e > 5.0).count();
    assert!(above as f64 > 0.9 * DRAWS as f64, "{above}");
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "optimised build only: scripts/test.sh runs it with --profile fast"
)]
fn dispersions_have_the_papers_sigma_and_nothing_else() {
    let winds = soundings();
    let options = ExperimentOptions::default();
    for c in &CASES {
        let spec = experiment::case_spec(c, &options, true, GuidanceKind::Paper);
        // The paper's 800 m square (half-width 400 m) with random heading.
        assert_eq!(
            spec.release_dispersion,
            parafoil_planner::montecarlo::ReleaseDispersion::PaperSquare {
                half_width_m: 400.0,
                random_heading: true
            }
        );
        assert_eq!(spec.navigation, c.navigation, "{}", c.id);
        assert_eq!(spec.mass_sigma, if c.mass { 0.1 } else { 0.0 });
        assert_eq!(spec.lift_sigma, if c.aero { 0.05 } else { 0.0 });
        assert_eq!(spec.drag_sigma, if c.aero { 0.05 } else { 0.0 });
        assert_eq!(
            spec.wind_error_fraction,
            if c.wind_error { 0.2 } else { 0.0 }
        );
        assert_eq!(spec.wind_error_model, WindErrorModel::Bound);
    }
    // Only navigation errors in Fig. 10; only the mass in Fig. 11.
    assert!(case("p1-navigation").navigation && !case("p1-navigation").wind_error);
    assert!(case("p1-mass").mass && !case("p1-mass").aero && !case("p1-mass").navigation);

    // The drawn factors: N(1, σ) with the paper's σ; C_L and C_D independent.
    let c = campaign("p1-all", &winds, &options);
    let draws: Vec<_> = (0..DRAWS).map(|i| c.draw(i).dispersions).collect();
    let mass: Vec<f64> = draws.iter().map(|d| d.mass_factor).collect();
    let lift: Vec<f64> = draws.iter().map(|d| d.lift_factor).collect();
    let drag: Vec<f64> = draws.iter().map(|d| d.drag_factor).collect();
    // The sample σ of n normal draws has a standard error σ/√(2n) (1.6 % of σ at n = 2000):
    // allow four of them; the mean has σ/√n.
    let n = DRAWS as f64;
    for (name, v, sigma) in [
        ("mass", &mass, 0.1),
        ("C_L", &lift, 0.05),
        ("C_D", &drag, 0.05),
    ] {
        let (m, sd) = mean_sd(v);
        eprintln!("{name}: mean {m:.4}, σ {sd:.4} (paper {sigma})");
        assert!(
            (m - 1.0).abs() < 4.0 * sigma / libm::sqrt(n),
            "{name} mean {m}"
        );
        assert!(
            (sd / sigma - 1.0).abs() < 4.0 / libm::sqrt(2.0 * n),
            "{name} σ {sd}"
        );
    }
    let (ml, sl) = mean_sd(&lift);
    let (md, sd) = mean_sd(&drag);
    let r = lift
        .iter()
        .zip(&drag)
        .map(|(a, b)| (a - ml) * (b - md))
        .sum::<f64>()
        / ((n - 1.0) * sl * sd);
    assert!(r.abs() < 4.0 / libm::sqrt(n), "C_L–C_D correlation {r}");
    // A case without a dispersion draws none.
    let nav = campaign("p1-navigation", &winds, &options);
    for i in 0..200 {
        let d = nav.draw(i).dispersions;
        assert_eq!(
            (d.mass_factor, d.lift_factor, d.drag_factor),
            (1.0, 1.0, 1.0)
        );
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "optimised build only: scripts/test.sh runs it with --profile fast"
)]
fn releases_fill_the_800_m_wind_fixed_square_with_uniform_headings() {
    let winds = soundings();
    let options = ExperimentOptions::default();
    for id in ["p1-all", "p2-all"] {
        let c = campaign(id, &winds, &options);
        let h = c.prepared().scenario.release.altitude_agl_m;
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        let mut bins = [0usize; 12];
        let (mut s, mut co) = (0.0, 0.0);
        let mut ground_offset = 0.0f64;
        for i in 0..DRAWS {
            let d = c.draw(i);
            let drift = DriftTable::new(&c.winds()[d.wind_index], &c.prepared().canopy);
            let w = drift.to_wind_fixed(d.release, h);
            xs.push(w.x);
            ys.push(w.y);
            ground_offset = ground_offset.max((d.release - w).length());
            assert!((0.0..360.0).contains(&d.heading_deg));
            bins[(d.heading_deg / 30.0) as usize] += 1;
            let (sa, ca) = libm::sincos(deg_to_rad(d.heading_deg));
            s += sa;
            co += ca;
        }
        // Inside the square, filling it: uniform on [−400, 400] has mean 0, variance 800²/12,
        // and 2000 draws come within a few metres of each edge.
        for v in [&xs, &ys] {
            assert!(v.iter().all(|x| x.abs() <= 400.0 + 1e-6));
            let (m, sd) = mean_sd(v);
            let sigma = 800.0 / libm::sqrt(12.0);
            let n = DRAWS as f64;
            assert!(m.abs() < 4.0 * sigma / libm::sqrt(n), "{id} mean {m}");
            // The variance of a uniform sample has a standard error of about 0.9 σ²·√(0.8/n)…
            // 4 % of σ on the σ is about four of them.
            assert!((sd / sigma - 1.0).abs() < 0.04, "{id} σ {sd}");
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            assert!(lo < -390.0 && hi > 390.0, "{id} {lo}..{hi}");
        }
        // The square is in the wind-fixed frame: the ground release points are shifted by the
        // drift (hundreds of metres in these soundings).
        assert!(ground_offset > 200.0, "{id}: {ground_offset}");
        // Headings uniform over [0, 360°): every 30° bin near n/12 (±5 standard errors) and a
        // mean resultant length of order 1/√n.
        let e = DRAWS as f64 / 12.0;
        for (k, &b) in bins.iter().enumerate() {
            assert!(
                (b as f64 - e).abs() < 5.0 * libm::sqrt(e),
                "{id} bin {k}: {b}"
            );
        }
        assert!(libm::hypot(s, co) / (DRAWS as f64) < 4.0 / libm::sqrt(DRAWS as f64));
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "optimised build only: scripts/test.sh runs it with --profile fast"
)]
fn wind_error_is_held_at_the_bound_in_the_experiment() {
    let winds = soundings();
    let options = ExperimentOptions::default();
    assert_eq!(options.wind_error, WindErrorModel::Bound);
    assert_eq!(options.guidances, DEFAULT_GUIDANCES.to_vec());
    // A single-wind campaign replays its runs as scenarios: the truth setup they build holds
    // |W̃| at 0.2·V0 in every knot.
    let one = vec![winds[0].clone()];
    let c = experiment::case_campaign(case("p1-wind"), &one, &options, true, GuidanceKind::Paper)
        .unwrap();
    for run in 0..5 {
        let scenario = c.run_scenario(run).unwrap();
        assert_eq!(scenario.errors.wind_error_model, WindErrorModel::Bound);
        let prepared = parafoil_planner::api::Prepared::new(scenario).unwrap();
        let setup = parafoil_planner::api::drop_setup(&prepared);
        assert_eq!(setup.wind_error.model, WindErrorModel::Bound);
        let bound = 0.2 * prepared.canopy.airspeed;
        let mut rng = parafoil_planner::sim::wind_error::Gaussian::new(
            <rand_chacha::ChaCha8Rng as rand_core::SeedableRng>::seed_from_u64(setup.seed),
        );
        let e = parafoil_planner::sim::wind_error::WindError::new(
            &setup.wind_error,
            prepared.canopy.airspeed,
            200.0,
            &mut rng,
        )
        .unwrap();
        assert!(e.knots().iter().all(|k| (k.length() - bound).abs() < 1e-9));
    }
    // `--wind-error soft` gives the soft reading.
    let soft = ExperimentOptions {
        wind_error: WindErrorModel::Soft,
        ..options
    };
    let spec = experiment::case_spec(case("p1-wind"), &soft, true, GuidanceKind::Paper);
    assert_eq!(spec.wind_error_model, WindErrorModel::Soft);
}
