//! Monte Carlo speed: one full closed-loop drop of Parafoil 1 from 600 m with the paper guidance
//! and with `adaptive` under every error (its wind-error filter busy; target ≤ 5 ms each) and 100 drops with all the paper's dispersions on one thread through
//! `Campaign::step` (target ≤ 1 s), plus the same 100 on 2 threads (`run_parallel`).

use criterion::{criterion_group, criterion_main, Criterion};
use parafoil_planner::api::{self, Prepared};
use parafoil_planner::guidance::select::Guidance;
use parafoil_planner::montecarlo::{Campaign, CampaignSpec};
use parafoil_planner::sim::drop::{fly, FlightRecord};

const SCENARIO: &str = r#"{
  "canopy": { "preset": "parafoil-1" },
  "wind": { "kind": "constant", "from_deg": 270, "speed_mps": 5 },
  "release": { "north_m": -300, "east_m": -200, "altitude_agl_m": 600, "heading_deg": 45 },
  "guidance": "paper"
}"#;

fn benches(c: &mut Criterion) {
    let prepared = Prepared::from_json(SCENARIO).expect("scenario");
    c.bench_function("paper_drop_p1_600m", |b| {
        b.iter(|| api::simulate(&prepared).expect("flight"))
    });
    // The same drop without the front's recording (plan copies, ground tracks): `fly` alone.
    let setup = api::drop_setup(&prepared);
    let mut record = FlightRecord::new();
    c.bench_function("paper_drop_p1_600m_fly", |b| {
        b.iter(|| {
            let mut law = Guidance::new(api::guidance_config(&prepared)).expect("guidance");
            fly(&setup, &mut law, &mut record).expect("flight")
        })
    });

    // `adaptive` (every addition, the wind-error Kalman filter among them) with navigation errors,
    // the wind error at its bound and a heavy canopy: the costliest per-cycle path.
    let adaptive = Prepared::from_json(&SCENARIO.replace(
        r#""guidance": "paper""#,
        r#""guidance": "adaptive",
  "errors": { "navigation": true, "wind_error_fraction": 0.2, "wind_error_model": "bound", "mass_factor": 1.1 }"#,
    ))
    .expect("adaptive scenario");
    let adaptive_setup = api::drop_setup(&adaptive);
    c.bench_function("adaptive_drop_p1_600m_all_errors_fly", |b| {
        b.iter(|| {
            let mut law = Guidance::new(api::guidance_config(&adaptive)).expect("guidance");
            fly(&adaptive_setup, &mut law, &mut record).expect("flight")
        })
    });

    // The paper's protocol (800 m square, random heading), as these figures were always taken;
    // campaigns now default to dispersing around the release (`ReleaseDispersion::default`).
    let spec = CampaignSpec {
        runs: 100,
        release_dispersion: parafoil_planner::montecarlo::ReleaseDispersion::PAPER,
        ..CampaignSpec::default()
    };
    let mut group = c.benchmark_group("campaign_100");
    group.sample_size(10);
    group.bench_function("step_1_thread", |b| {
        b.iter(|| {
            let mut campaign = Campaign::new(prepared.clone(), spec).expect("campaign");
            campaign.step(spec.runs)
        })
    });
    group.bench_function("run_parallel_2_threads", |b| {
        b.iter(|| {
            let mut campaign = Campaign::new(prepared.clone(), spec).expect("campaign");
            campaign.run_parallel(2, &|_| {}).expect("parallel")
        })
    });
    group.finish();
}

criterion_group!(montecarlo, benches);
criterion_main!(montecarlo);
