//! Monte Carlo acceptance (issue 6): campaigns are reproducible — the same seed gives the same
//! report, chunked and parallel runs agree, a run replayed through `api::simulate` lands exactly
//! where the campaign says, and a golden digest pins the numbers (the same constant is asserted
//! in wasm by tests/wasm.rs, proving native and wasm builds agree bit for bit). A campaign split
//! into shards and merged is the unsharded campaign exactly, and merge refuses foreign records.

#[path = "common/goldens.rs"]
mod goldens;

use parafoil_planner::api::{self, Prepared};
use parafoil_planner::montecarlo::{Campaign, CampaignSpec, Records, RunFailure, RunResult, Shard};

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

/// The golden campaign of tests/data/goldens.json: P1 from 600 m in a 5 m/s west wind; its
/// campaign block is the paper's all-dispersions case (5 runs, seed 1). The other campaigns here
/// fly its scenario with their own specification.
fn golden_campaign() -> String {
    goldens::campaign_scenario()
}

fn campaign(runs: usize, seed: u64) -> Campaign {
    let p = Prepared::from_json(&golden_campaign()).unwrap();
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
    let p = Prepared::from_json(&golden_campaign()).unwrap();
    let spec = p.scenario.campaign.unwrap();
    let mut c = Campaign::new(p, spec).unwrap();
    c.step(spec.runs);
    let digest = landing_digest(c.results());
    println!("golden campaign digest {digest:#018x}");
    assert_eq!(digest, goldens::campaign_digest());
}

/// Three shards (one flown in parallel, one chunked), merged into the first in any order: the
/// same results, failures and statistics as the campaign flown whole.
#[test]
fn sharded_and_merged_campaign_is_the_whole_campaign() {
    let runs = 7;
    let mut whole = campaign(runs, 5);
    whole.step(runs);
    let shard = |index: usize| {
        let mut c = campaign(runs, 5);
        c.set_shard(Shard { index, count: 3 }).unwrap();
        c
    };
    let mut first = shard(0);
    let mut second = shard(1);
    let mut third = shard(2);
    assert_eq!(
        [first.shard_runs(), second.shard_runs(), third.shard_runs()],
        [3, 2, 2]
    );
    while !first.step(1).finished {}
    second.run_parallel(2, &|_| {}).unwrap();
    let p = third.step(5);
    assert_eq!((p.done, p.total, p.finished), (2, 2, true));
    assert_eq!(
        third.results().iter().map(|r| r.run).collect::<Vec<_>>(),
        [2, 5]
    );
    first.merge(&third.records()).unwrap();
    first.merge(&second.records()).unwrap();
    assert_eq!(
        format!("{:?}", first.results()),
        format!("{:?}", whole.results())
    );
    assert_eq!(
        format!("{:?}", first.failures()),
        format!("{:?}", whole.failures())
    );
    assert_eq!(
        format!("{:?}", first.statistics()),
        format!("{:?}", whole.statistics())
    );
    // Merging the same records twice, or another campaign's, is refused and adds nothing.
    let err = first.merge(&second.records()).unwrap_err().to_string();
    assert!(
        err.contains("records.results[0].run") && err.contains("already held"),
        "{err}"
    );
    let mut other = campaign(runs, 6);
    other.set_shard(Shard { index: 1, count: 3 }).unwrap();
    other.step(1);
    let mut fresh = shard(0);
    fresh.step(3);
    let err = fresh.merge(&other.records()).unwrap_err().to_string();
    assert!(err.contains("records.campaign"), "{err}");
    assert_eq!(fresh.results().len(), 3);
    // More shards than runs: the extra shards are empty and finished.
    let mut empty = campaign(2, 5);
    empty.set_shard(Shard { index: 3, count: 4 }).unwrap();
    let p = empty.step(10);
    assert_eq!((p.done, p.total, p.finished), (0, 0, true));
}

/// Bad shards and bad records give errors that name the field.
#[test]
fn shard_and_merge_errors_name_the_field() {
    let mut c = campaign(4, 1);
    for (shard, field) in [
        (Shard { index: 0, count: 0 }, "shard.count"),
        (Shard { index: 2, count: 2 }, "shard.index"),
        (
            Shard {
                index: 0,
                count: 100_000,
            },
            "shard.count",
        ),
    ] {
        let err = c.set_shard(shard).unwrap_err().to_string();
        assert!(err.contains(field), "{shard:?}: {err}");
    }
    c.step(1);
    let err = c
        .set_shard(Shard { index: 0, count: 2 })
        .unwrap_err()
        .to_string();
    assert!(err.contains("shard") && err.contains("first run"), "{err}");

    let mut donor = campaign(4, 1);
    donor.set_shard(Shard { index: 1, count: 2 }).unwrap();
    donor.step(2);
    let good = donor.records();
    let mut c = campaign(4, 1);
    c.set_shard(Shard { index: 0, count: 2 }).unwrap();
    let tamper = |f: &dyn Fn(&mut Records)| {
        let mut r = good.clone();
        f(&mut r);
        r
    };
    let fail = |run: usize| RunFailure {
        run,
        reason: "diverged".into(),
        error: "made up".into(),
    };
    let cases: Vec<(Records, &str, &str)> = vec![
        (
            tamper(&|r| r.campaign ^= 1),
            "records.campaign",
            "another campaign",
        ),
        (
            tamper(&|r| r.results[1].run = 9),
            "records.results[1].run",
            "below",
        ),
        // Run 2 is shard 0's own: merging it would count it twice once shard 0 flies it.
        (
            tamper(&|r| r.results[1].run = 2),
            "records.results[1].run",
            "own shard",
        ),
        (
            tamper(&|r| r.results[0].seed ^= 1),
            "records.results[0].seed",
            "seed",
        ),
        (
            tamper(&|r| r.results[0].wind_index = 3),
            "records.results[0].wind_index",
            "below",
        ),
        (
            tamper(&|r| r.results[1].east_m = f64::NAN),
            "records.results[1].east_m",
            "finite",
        ),
        (
            tamper(&|r| r.results.push(r.results[0])),
            "records.results",
            "more than once",
        ),
        (
            tamper(&|r| r.failures.push(fail(3))),
            "records.failures[0].run",
            "not a failed",
        ),
        (
            tamper(&|r| r.results[0].failed = true),
            "records.failures",
            "no failure entry",
        ),
        (
            tamper(&|r| {
                r.results[0].failed = true;
                r.failures.push(fail(1));
                r.failures.push(fail(1));
            }),
            "records.failures",
            "more than one failure entry",
        ),
    ];
    for (records, field, why) in cases {
        let err = c.merge(&records).unwrap_err().to_string();
        assert!(err.contains(field) && err.contains(why), "{field}: {err}");
        assert!(c.results().is_empty(), "nothing is added on error");
    }
    // A failed run with its one failure entry is accepted.
    let mut one_failure = campaign(4, 1);
    one_failure.set_shard(Shard { index: 0, count: 2 }).unwrap();
    one_failure
        .merge(&tamper(&|r| {
            r.results[0].failed = true;
            r.failures.push(fail(1));
        }))
        .unwrap();
    assert_eq!(one_failure.failures().len(), 1);
    // Another campaign with the same seed but other dispersions is told apart too.
    let p = Prepared::from_json(&golden_campaign()).unwrap();
    let spec = CampaignSpec {
        runs: 4,
        seed: 1,
        mass_sigma: 0.2,
        ..CampaignSpec::default()
    };
    let mut lookalike = Campaign::new(p, spec).unwrap();
    lookalike.set_shard(Shard { index: 1, count: 2 }).unwrap();
    lookalike.step(1);
    let err = c.merge(&lookalike.records()).unwrap_err().to_string();
    assert!(err.contains("records.campaign"), "{err}");
    // An unsplit campaign flies every run itself: it merges nothing.
    let mut whole = campaign(4, 1);
    let err = whole.merge(&good).unwrap_err().to_string();
    assert!(err.contains("own shard"), "{err}");
    c.merge(&good).unwrap();
    assert_eq!(c.results().len(), 2);
    let p = c.progress();
    assert_eq!(
        (p.done, p.total),
        (0, 2),
        "progress counts this shard's own runs"
    );
}
