//! Sharded campaigns and studies through GNU parallel (issue 18): `parafoil montecarlo …
//! --shard K/N --records FILE` run as four jobs by `parallel`, then `parafoil merge`, must print
//! the unsplit campaign's report byte for byte (text and JSON); a missing shard, a repeated one
//! and one of another campaign are refused, naming the file and the runs. The same for
//! `parafoil study` sharded by sounding. GNU parallel is installed (Debian package) when missing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const BIN: &str = env!("CARGO_BIN_EXE_parafoil");

fn work_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("parafoil-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// GNU parallel on PATH, installed with apt-get when it is not (the test machine runs as root).
/// Once per test binary: two tests installing at once would race for dpkg's lock.
fn ensure_parallel() {
    static INSTALL: std::sync::Once = std::sync::Once::new();
    INSTALL.call_once(install_parallel);
}

fn install_parallel() {
    let present = || {
        Command::new("parallel")
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if present() {
        return;
    }
    let install = || {
        Command::new("apt-get")
            .args(["install", "-y", "-q", "parallel"])
            .env("DEBIAN_FRONTEND", "noninteractive")
            .status()
            .is_ok_and(|s| s.success())
    };
    if !install() {
        let _ = Command::new("apt-get").args(["update", "-q"]).status();
        assert!(install(), "apt-get install -y parallel failed");
    }
    assert!(
        present(),
        "GNU parallel is still not on PATH after installing it"
    );
}

fn parafoil(args: &[&str]) -> Output {
    Command::new(BIN).args(args).output().unwrap()
}

fn ok(out: Output, what: &str) -> String {
    assert!(
        out.status.success(),
        "{what}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

/// The refusal of `parafoil ARGS`: exit 2, and the message on stderr.
fn refused(args: &[&str]) -> String {
    let out = parafoil(args);
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(
        out.status.code(),
        Some(2),
        "{args:?} was not refused: {err}"
    );
    assert!(out.stdout.is_empty(), "a refused merge printed a report");
    err
}

/// `parallel -j 2 COMMAND ::: 0 1 2 3` (`{}` is the shard index).
fn run_parallel(command: &str) {
    let status = Command::new("parallel")
        .args(["--will-cite", "--halt", "now,fail=1", "-j", "2", command])
        .args([":::", "0", "1", "2", "3"])
        .status()
        .unwrap();
    assert!(status.success(), "parallel {command} failed");
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_campaign_sharded_through_gnu_parallel_merges_to_the_unsplit_run() {
    ensure_parallel();
    let dir = work_dir("shards");
    let scenario = dir.join("scenario.json");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/p1-constant-wind.json"),
        &scenario,
    )
    .unwrap();
    let base = ["montecarlo", s(&scenario), "--runs", "40", "--threads", "1"];
    let text = ok(parafoil(&base), "unsplit");
    let json = ok(
        parafoil(&[&base[..], &["--json"]].concat()),
        "unsplit --json",
    );
    assert!(text.contains("runs ") && json.contains("\"landings\""));

    // Shard index from the environment (auto/4), as GNU parallel hands it over.
    run_parallel(&format!(
        "env PARAFOIL_SHARD_INDEX={{}} {BIN} montecarlo {} --runs 40 --threads 1 --shard auto/4 \
         --records {}/{{}}.json",
        s(&scenario),
        s(&dir)
    ));
    let shard = |k: usize| dir.join(format!("{k}.json")).to_str().unwrap().to_string();
    let all: Vec<String> = [3, 1, 0, 2].map(shard).to_vec();
    let all: Vec<&str> = all.iter().map(String::as_str).collect();
    assert_eq!(
        ok(parafoil(&[&["merge"], &all[..]].concat()), "merge"),
        text
    );
    assert_eq!(
        ok(
            parafoil(&[&["merge", "--json"], &all[..]].concat()),
            "merge --json"
        ),
        json
    );

    // A shard missing: named with its runs.
    let err = refused(&["merge", &shard(0), &shard(1), &shard(3)]);
    assert!(
        err.contains("missing shard 2/4") && err.contains("runs 2, 6, 10"),
        "{err}"
    );
    // A shard repeated: both files named.
    let err = refused(&[
        "merge",
        &shard(0),
        &shard(1),
        &shard(2),
        &shard(3),
        &shard(1),
    ]);
    assert!(
        err.contains("repeats shard 1/4") && err.contains("runs 1, 5, 9"),
        "{err}"
    );
    assert_eq!(err.matches(&shard(1)).count(), 2, "{err}");
    // A shard of another campaign: another seed, and another number of runs.
    for (flag, value, file) in [("--seed", "2", "seed.json"), ("--runs", "44", "runs.json")] {
        let other = dir.join(file);
        let mut args = vec![
            "montecarlo",
            s(&scenario),
            "--threads",
            "1",
            "--shard",
            "2/4",
        ];
        args.extend(["--records", s(&other), flag, value]);
        if flag == "--seed" {
            args.extend(["--runs", "40"]);
        }
        ok(parafoil(&args), "foreign shard");
        let err = refused(&["merge", &shard(0), &shard(1), s(&other), &shard(3)]);
        assert!(
            err.contains(s(&other))
                && err.contains("another campaign")
                && err.contains("runs 2, 6"),
            "{err}"
        );
    }
    // The index from a Slurm array (1-based here: less SLURM_ARRAY_TASK_MIN) and from a
    // Kubernetes Indexed Job: the same records as the shard GNU parallel flew.
    let two = std::fs::read(shard(2)).unwrap();
    for (vars, file) in [
        (
            vec![("SLURM_ARRAY_TASK_ID", "3"), ("SLURM_ARRAY_TASK_MIN", "1")],
            "slurm.json",
        ),
        (vec![("JOB_COMPLETION_INDEX", "2")], "k8s.json"),
    ] {
        let out_file = dir.join(file);
        let mut cmd = Command::new(BIN);
        cmd.args(base)
            .args(["--shard", "auto/4", "--records", s(&out_file)])
            .env_remove("PARAFOIL_SHARD_INDEX")
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("SLURM_ARRAY_TASK_MIN")
            .env_remove("JOB_COMPLETION_INDEX");
        for (k, v) in vars {
            cmd.env(k, v);
        }
        ok(cmd.output().unwrap(), file);
        assert!(
            std::fs::read(&out_file).unwrap() == two,
            "{file} differs from 2.json"
        );
    }
    // Resume: a shard whose records are already there is not flown again.
    let out = parafoil(&[&base[..], &["--shard", "0/4", "--records", &shard(0)]].concat());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && err.contains("skipped"), "{err}");
    // Refused shard specifications, naming the flag.
    let unused = shard(9);
    for bad in ["4/4", "x/4", "1/0", "auto/4"] {
        let args = [&base[..], &["--shard", bad, "--records", &unused]].concat();
        let out = Command::new(BIN)
            .args(&args)
            .env_remove("PARAFOIL_SHARD_INDEX")
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("JOB_COMPLETION_INDEX")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            out.status.code() == Some(2) && err.contains("--shard"),
            "{bad}: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Splits one CSV line into fields (RFC 4180 quoting).
fn csv_fields(line: &str) -> Vec<String> {
    let mut fields = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                fields.last_mut().unwrap().push('"');
            }
            ('"', _) => quoted = !quoted,
            (',', false) => fields.push(String::new()),
            (c, _) => fields.last_mut().unwrap().push(c),
        }
    }
    fields
}

#[test]
fn a_study_over_every_sounding_writes_one_csv_row_each_and_merges_from_gnu_parallel() {
    ensure_parallel();
    let dir = work_dir("study");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data");
    let scenario = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/p1-constant-wind.json");
    let soundings = data.join("soundings");
    // The real samples in other formats that hold soundings the parsers read (IGRA 2, Wyoming
    // text); the others in that folder are formats the study does not read.
    let more = [
        "wind-formats/igra2-usm00070026-data.txt",
        "wind-formats/uwyo-text-metpy-oun-2011052212.txt",
        "wind-formats/uwyo-text-metpy-jan20.txt",
    ]
    .map(|f| data.join(f));
    let mut winds = vec!["--winds".to_string(), s(&soundings).to_string()];
    for f in &more {
        winds.extend(["--winds".to_string(), s(f).to_string()]);
    }
    let winds: Vec<&str> = winds.iter().map(String::as_str).collect();
    let base = [
        &["study", s(&scenario), "--runs", "2", "--threads", "2"],
        &winds[..],
    ]
    .concat();
    let csv_path = dir.join("study.csv");
    ok(
        parafoil(&[&base[..], &["--csv", s(&csv_path)]].concat()),
        "study --csv",
    );
    let csv = std::fs::read_to_string(&csv_path).unwrap();

    // How many soundings each file holds, as the sounding parser lists them.
    let mut files: Vec<PathBuf> = std::fs::read_dir(&soundings)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x != "md"))
        .collect();
    files.sort();
    files.extend(more.iter().cloned());
    let per_file: Vec<(String, usize)> = files
        .iter()
        .map(|p| {
            let text = std::fs::read_to_string(p).unwrap();
            // The IGRA 2 sample holds three soundings, the last cut off after its header (the
            // lister refuses the file): one row each all the same, by its `#` header lines.
            let n = if p.to_string_lossy().contains("igra2") {
                text.lines().filter(|l| l.starts_with('#')).count()
            } else {
                parafoil_planner::wind::sounding::list_soundings(&text)
                    .unwrap_or_else(|e| panic!("{}: {e}", p.display()))
                    .len()
            };
            (p.file_name().unwrap().to_string_lossy().into_owned(), n)
        })
        .collect();
    let count = |name: &str| per_file.iter().find(|(f, _)| f == name).unwrap().1;
    // The multi-sounding pages (tests/data/soundings/SOURCES.md): 20 and 12 soundings.
    assert_eq!(count("uwyo-tfx-multi-2021-02.html"), 20);
    assert_eq!(count("uwyo-oun-multi-2013-05.html"), 12);
    assert_eq!(count("igra2-usm00070026-data.txt"), 3);
    let total: usize = per_file.iter().map(|(_, n)| n).sum();

    let mut lines = csv.lines();
    let header = csv_fields(lines.next().unwrap());
    let column = |name: &str| {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name:?} in {header:?}"))
    };
    for (name, unit) in [
        ("time", "UTC"),
        ("eta_release", "1"),
        ("miss_mean", "m"),
        ("miss_p50", "m"),
        ("miss_p90", "m"),
        ("cep50", "m"),
        ("heading_error_mean", "deg"),
    ] {
        column(&format!("{name} [{unit}]"));
    }
    let rows: Vec<Vec<String>> = lines.map(csv_fields).collect();
    assert_eq!(rows.len(), total, "one row per sounding");
    let (file, pick, station, time) = (
        column("file"),
        column("pick"),
        column("station"),
        column("time [UTC]"),
    );
    let (status, eta, feasible) = (
        column("status"),
        column("eta_release [1]"),
        column("feasible"),
    );
    let (runs, landed, failed) = (column("runs"), column("landed"), column("failed"));
    let (p50, p90) = (column("miss_p50 [m]"), column("miss_p90 [m]"));
    let mut flown = 0;
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), header.len(), "row {i}: {row:?}");
        assert_eq!(row[column("index")], i.to_string());
        let n = count(&row[file]);
        assert!(row[pick].parse::<usize>().unwrap() < n, "{row:?}");
        if row[status] != "ok" {
            assert!(
                !row[column("error")].is_empty() && row[runs] == "0",
                "{row:?}"
            );
            continue;
        }
        flown += 1;
        let e: f64 = row[eta].parse().unwrap();
        assert_eq!(row[feasible] == "true", e >= 0.0, "{row:?}");
        let (r, l, f): (usize, usize, usize) = (
            row[runs].parse().unwrap(),
            row[landed].parse().unwrap(),
            row[failed].parse().unwrap(),
        );
        assert_eq!((r, l + f), (2, 2), "{row:?}");
        if l > 0 {
            let (a, b): (f64, f64) = (row[p50].parse().unwrap(), row[p90].parse().unwrap());
            assert!(a.is_finite() && a <= b, "{row:?}");
        }
    }
    assert!(flown * 2 > total, "most soundings fly: {flown} of {total}");
    // Station and time of every sounding of the Norman month page: 12 distinct times at OUN.
    let oun: Vec<&Vec<String>> = rows
        .iter()
        .filter(|r| r[file] == "uwyo-oun-multi-2013-05.html")
        .collect();
    assert!(
        oun.iter()
            .all(|r| r[station].contains("OUN") || r[station].contains("72357")),
        "{oun:?}"
    );
    let mut times: Vec<&str> = oun.iter().map(|r| r[time].as_str()).collect();
    times.dedup();
    assert_eq!(times.len(), 12, "{times:?}");

    // Four shards through GNU parallel, merged: the unsplit CSV byte for byte.
    let quoted: Vec<String> = base.iter().map(|a| format!("'{a}'")).collect();
    run_parallel(&format!(
        "{BIN} {} --shard {{}}/4 --records {}/{{}}.json",
        quoted.join(" "),
        s(&dir)
    ));
    let shard = |k: usize| dir.join(format!("{k}.json")).to_str().unwrap().to_string();
    let merged = ok(
        parafoil(&["merge", &shard(2), &shard(0), &shard(3), &shard(1)]),
        "merge study",
    );
    assert_eq!(merged, csv);
    let json = ok(
        parafoil(&[
            "merge",
            "--json",
            &shard(0),
            &shard(1),
            &shard(2),
            &shard(3),
        ]),
        "merge study --json",
    );
    assert_eq!(json.lines().count(), total);
    let err = refused(&["merge", &shard(0), &shard(1), &shard(3)]);
    assert!(
        err.contains("missing shard 2/4") && err.contains("soundings 2, 6"),
        "{err}"
    );
    let err = refused(&[
        "merge",
        &shard(0),
        &shard(1),
        &shard(2),
        &shard(3),
        &shard(0),
    ]);
    assert!(err.contains("repeats shard 0/4"), "{err}");
    // A shard of another study (3 runs per sounding instead of 2).
    let other = dir.join("other.json");
    let mut args = base.clone();
    args[3] = "3";
    ok(
        parafoil(&[&args[..], &["--shard", "1/4", "--records", s(&other)]].concat()),
        "foreign study shard",
    );
    let err = refused(&["merge", &shard(0), s(&other), &shard(2), &shard(3)]);
    assert!(
        err.contains(s(&other)) && err.contains("another study"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_study_selected_by_date_and_hour_gives_drop_plan_columns_and_aggregates_that_merge_exactly() {
    ensure_parallel();
    let dir = work_dir("study-season");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // A scenario with an aircraft and a run-in: the CARP and reach columns are filled.
    let scenario = root.join("examples/drop-static-line.json");
    let soundings = root.join("tests/data/soundings");
    let base = [
        "study",
        s(&scenario),
        "--winds",
        s(&soundings),
        "--runs",
        "2",
        "--threads",
        "2",
        "--from",
        "2013-05-01",
        "--to",
        "2021-02-28",
        "--hours",
        "00,12",
    ];
    let (csv_path, agg_path) = (dir.join("rows.csv"), dir.join("agg.csv"));
    ok(
        parafoil(
            &[
                &base[..],
                &["--csv", s(&csv_path), "--aggregates", s(&agg_path)],
            ]
            .concat(),
        ),
        "study --aggregates",
    );
    let csv = std::fs::read_to_string(&csv_path).unwrap();
    let agg = std::fs::read_to_string(&agg_path).unwrap();

    // The soundings the selection should keep, counted from the parser's own listing.
    let mut expected = 0;
    for entry in std::fs::read_dir(&soundings).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|x| x == "md") {
            continue;
        }
        let text = std::fs::read_to_string(&p).unwrap();
        for sounding in parafoil_planner::wind::sounding::list_soundings(&text).unwrap() {
            let t = sounding.time.unwrap_or_default();
            let day = t.get(..10).unwrap_or("");
            let hour = t.get(11..13).unwrap_or("");
            if ("2013-05-01"..="2021-02-28").contains(&day) && (hour == "00" || hour == "12") {
                expected += 1;
            }
        }
    }
    let mut lines = csv.lines();
    let header = csv_fields(lines.next().unwrap());
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let rows: Vec<Vec<String>> = lines.map(csv_fields).collect();
    assert!(
        expected > 10,
        "the selection keeps a season's worth: {expected}"
    );
    assert_eq!(rows.len(), expected, "one row per kept sounding");
    let num = |r: &Vec<String>, c: &str| r[col(c)].parse::<f64>().unwrap_or(f64::NAN);
    let mut with_carp = 0;
    for (i, r) in rows.iter().enumerate() {
        assert_eq!(
            r[col("index")],
            i.to_string(),
            "indexed over the kept soundings"
        );
        let t = &r[col("time [UTC]")];
        assert!(("2013-05-01".."2021-03-01").contains(&t.as_str()), "{t}");
        assert!(t[11..13] == *"00" || t[11..13] == *"12", "{t}");
        if r[col("status")] != "ok" {
            continue;
        }
        let p = num(r, "reach_probability [1]");
        assert!((0.0..=1.0).contains(&p), "{r:?}");
        let window = num(r, "carp_window [s]");
        if num(r, "carp_north [m]").is_finite() {
            with_carp += 1;
            assert!(num(r, "carp_east [m]").is_finite() && window > 0.0, "{r:?}");
        } else {
            assert!(r[col("carp_window [s]")].is_empty(), "{r:?}");
        }
    }
    assert!(
        with_carp * 2 > rows.len(),
        "most kept soundings have a CARP"
    );

    // Aggregates: all, then months, then hours; each group's counts are its rows'.
    let mut agg_lines = agg.lines();
    let agg_header = csv_fields(agg_lines.next().unwrap());
    let acol = |name: &str| agg_header.iter().position(|h| h == name).unwrap();
    let groups: Vec<Vec<String>> = agg_lines.map(csv_fields).collect();
    assert_eq!(groups[0][..2], ["all", "all"]);
    let rows_of = |group: &str, key: &str| -> Vec<&Vec<String>> {
        rows.iter()
            .filter(|r| {
                let t = &r[col("time [UTC]")];
                match group {
                    "month" => t[5..7] == *key,
                    "hour" => t[11..13] == *key,
                    _ => true,
                }
            })
            .collect()
    };
    let mut months = 0;
    for g in &groups {
        let members = rows_of(&g[0], &g[1]);
        let sum = |c: &str| -> usize {
            members
                .iter()
                .map(|r| r[col(c)].parse::<usize>().unwrap())
                .sum()
        };
        assert_eq!(g[acol("soundings")], members.len().to_string(), "{g:?}");
        let feasible = members
            .iter()
            .filter(|r| r[col("feasible")] == "true")
            .count();
        assert_eq!(g[acol("feasible")], feasible.to_string(), "{g:?}");
        assert_eq!(g[acol("landed")], sum("landed").to_string(), "{g:?}");
        let (c50, c90): (f64, f64) = (
            g[acol("cep50 [m]")].parse().unwrap(),
            g[acol("cep90 [m]")].parse().unwrap(),
        );
        assert!(c50 <= c90, "{g:?}");
        if g[0] == "month" {
            months += members.len();
        }
        if g[0] == "hour" {
            assert!(g[1] == "00" || g[1] == "12", "{g:?}");
        }
    }
    assert_eq!(
        months,
        rows.len(),
        "the months partition the kept soundings"
    );

    // Four shards through GNU parallel, merged: rows and aggregates byte for byte.
    let quoted: Vec<String> = base.iter().map(|a| format!("'{a}'")).collect();
    run_parallel(&format!(
        "{BIN} {} --shard {{}}/4 --records {}/{{}}.json",
        quoted.join(" "),
        s(&dir)
    ));
    let merged_agg = dir.join("merged-agg.csv");
    let shard = |k: usize| dir.join(format!("{k}.json")).to_str().unwrap().to_string();
    let merged = ok(
        parafoil(&[
            "merge",
            &shard(3),
            &shard(1),
            &shard(0),
            &shard(2),
            "--aggregates",
            s(&merged_agg),
        ]),
        "merge study --aggregates",
    );
    assert_eq!(merged, csv);
    assert_eq!(std::fs::read_to_string(&merged_agg).unwrap(), agg);
    // A selection that keeps nothing is refused, naming it.
    let err = refused(&[
        "study",
        s(&scenario),
        "--winds",
        s(&soundings),
        "--from",
        "1990-01-01",
        "--to",
        "1990-12-31",
    ]);
    assert!(err.contains("--from") && err.contains("keep none"), "{err}");
    let err = refused(&[
        "study",
        s(&scenario),
        "--winds",
        s(&soundings),
        "--hours",
        "25",
    ]);
    assert!(err.contains("--hours"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}
