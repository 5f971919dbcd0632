//! Monte Carlo acceptance (issue 6): campaigns are reproducible — the same seed gives the same
//! report, chunked and parallel runs agree, a run replayed through `api::simulate` lands exactly
//! where the campaign says, and a golden digest pins the numbers (the same constant is asserted
//! in wasm by tests/wasm.rs, proving native and wasm builds agree bit for bit).

use parafoil_planner::api::{self, Prepared};
use parafoil_planner::montecarlo::{Campaign, CampaignSpec, RunResult};

/// FNV-1a over the landing points of the runs (`f64::to_bits`, north then east).
pub fn landing_digest(results: &[RunResult]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for r in results {
        for v in [r.north_m, r.east_m] {
            for b in v.to_bits().to_le_bytes() {
                h ^= u64::from(b);
                h = h.wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    h
}

/// Golden digest of [`GOLDEN_CAMPAIGN`]: 5 runs, all the paper's dispersions, seed 1.
pub const GOLDEN_CAMPAIGN_DIGEST: u64 = 0x79de_286c_b477_f5f6;

/// P1 from 600 m in a 5 m/s west wind; the campaign block is the paper's all-dispersions case.
pub const GOLDEN_CAMPAIGN: &str = r#"{
  "canopy": { "preset": "parafoil-1" },
  "wind": { "kind": "constant", "from_deg": 270, "speed_ms": 5 },
  "release": { "north_m": 0, "east_m": 0, "altitude_agl_m": 600, "heading_deg": 0 },
  "campaign": { "runs": 5, "seed": 1 }
}"#;

fn campaign(runs: usize, seed: u64) -> Campaign {
    let p = Prepared::from_json(GOLDEN_CAMPAIGN).unwrap();
    let spec = CampaignSpec {
        runs,
        seed,
        ..CampaignSpec::default()
    };
    Campaign::new(p, spec).unwrap()
}

#[test]
fn same_seed_gives_the_same_report_and_parallel_matches_step() {
    let runs = 6;
    let mut a = campaign(runs, 3);
    while !a.step(2).finished {}
    let mut b = campaign(runs, 3);
    while !b.step(4).finished {}
    let mut c = campaign(runs, 3);
    c.run_parallel(2, &|_| {}).unwrap();
    assert_eq!(format!("{:?}", a.results()), format!("{:?}", b.results()));
    assert_eq!(format!("{:?}", a.results()), format!("{:?}", c.results()));
    assert_eq!(
        format!("{:?}", a.statistics()),
        format!("{:?}", c.statistics())
    );
    assert!(a.failures().is_empty(), "{:?}", a.failures());
    // Another seed gives other drops.
    let mut d = campaign(runs, 4);
    d.step(runs);
    assert_ne!(landing_digest(a.results()), landing_digest(d.results()));
    let s = a.statistics();
    println!(
        "campaign seed 3, {runs} runs: mean miss {:.2} m, median {:.2} m, max {:.2} m",
        s.miss_mean_m, s.miss_median_m, s.miss_max_m
    );
}

#[test]
fn a_run_replayed_through_simulate_lands_where_the_campaign_says() {
    let mut c = campaign(4, 9);
    c.step(4);
    for run in [0, 3] {
        let scenario = c.run_scenario(run).unwrap();
        let out = api::simulate(&Prepared::new(scenario).unwrap()).unwrap();
        let r = c.results()[run];
        assert_eq!(
            out.landing_north_m.to_bits(),
            r.north_m.to_bits(),
            "run {run}"
        );
        assert_eq!(
            out.landing_east_m.to_bits(),
            r.east_m.to_bits(),
            "run {run}"
        );
        assert_eq!(out.miss_m.to_bits(), r.miss_m.to_bits(), "run {run}");
    }
    assert!(c.run_scenario(4).is_err());
}

#[test]
fn golden_campaign_digest() {
    let p = Prepared::from_json(GOLDEN_CAMPAIGN).unwrap();
    let spec = p.scenario.campaign.unwrap();
    let mut c = Campaign::new(p, spec).unwrap();
    c.step(spec.runs);
    let digest = landing_digest(c.results());
    println!("golden campaign digest {digest:#018x}");
    assert_eq!(digest, GOLDEN_CAMPAIGN_DIGEST);
}
