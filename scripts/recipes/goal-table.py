#!/usr/bin/env python3
"""Issue 19's tables from `parafoil paper --json-out` reports (README, "Issue 19").

goal REPORT            the goal table: `adaptive` against the published mean and max, the
                       heading goal, the touchdown goal against `paper` in the same report
                       (so REPORT must hold both guidances), control travel, failures.
ablation NAME=REPORT…  one column per report: mean / max of 100 (median) / share > 30° off
                       heading (%) / landings > 90° off, of its `adaptive` cells.
heading REPORT         the `adaptive` lat+lon landings more than 90° off: case, run, miss,
                       heading error, touchdown speed over the ground.
paired OFF ON          per cell, the mean miss of report OFF → report ON and the paired t of
                       the change (the same drops: the same seed and cells), the signed
                       along-track mean and the touchdown speeds.

Only the standard library: the reports are the experiment's own JSON.
"""
import json
import sys

TOUCHDOWN_ROUNDING = 0.05  # m/s: the table's rounding, allowed on the touchdown goal


def cells(path, guidance="adaptive"):
    with open(path) as f:
        report = json.load(f)
    return {(c["case"], c["mode"]): c for c in report["cells"] if c["guidance"] == guidance}


def mode_name(mode):
    return "lat+lon" if mode == "lateral-longitudinal" else "lateral"


def n_over_90(cell):
    return sum(1 for r in cell["landings"] if not r["failed"] and r["heading_error_deg"] > 90.0)


def mark(ok):
    return "✓" if ok else "✗"


def num(x):
    return f"{x:g}"


def goal(path):
    ours, paper = cells(path), cells(path, "paper")
    print("| case | mode | mean (paper) | max/100 median (paper max) | hdg med / p90 / n>90° "
          "| td h/v (`paper`) | travel bank° / brake (`paper`) | fail |")
    print("|---|---|---|---|---|---|---|---:|")
    for key, c in ours.items():
        s, p = c["statistics"], paper[key]["statistics"]
        pub = c["published"]
        mean, mx = s["miss_m"]["mean"], s["max_of_100"]["median_m"]
        h = s["heading_error"]
        n90 = n_over_90(c)
        lat_lon = key[1] == "lateral-longitudinal"
        if lat_lon:
            hdg_ok = h["median_deg"] <= 5.0 and h["p90_deg"] <= 15.0 and n90 == 0
        else:
            hdg_ok = h["median_deg"] <= 10.0
        th, tv = s["touchdown_horizontal_mps"]["mean"], s["touchdown_vertical_mps"]["mean"]
        ph, pv = p["touchdown_horizontal_mps"]["mean"], p["touchdown_vertical_mps"]["mean"]
        td_ok = th <= ph + TOUCHDOWN_ROUNDING and tv <= pv + TOUCHDOWN_ROUNDING
        fail = s["failed"]
        print(
            f"| {key[0]} | {mode_name(key[1])} "
            f"| {mean:.2f} ({num(pub['mean_m'])}) {mark(mean <= pub['mean_m'])} "
            f"| {mx:.1f} ({num(pub['max_m'])}) {mark(mx <= pub['max_m'])} "
            f"| {h['median_deg']:.1f} / {h['p90_deg']:.1f} / {n90} {mark(hdg_ok)} "
            f"| {th:.1f}/{tv:.1f} ({ph:.1f}/{pv:.1f}) {mark(td_ok)} "
            f"| {s['bank_travel_deg']['mean']:.0f} / {s['brake_travel']['mean']:.2f} "
            f"({p['bank_travel_deg']['mean']:.0f} / {p['brake_travel']['mean']:.2f}) "
            f"| {fail} |"
        )


def ablation(columns):
    reports = [(name, cells(path)) for name, path in (c.split("=", 1) for c in columns)]
    print("| case | mode | " + " | ".join(name for name, _ in reports) + " |")
    print("|---|---|" + "---|" * len(reports))
    for key in reports[0][1]:
        row = []
        for _, r in reports:
            c = r[key]
            s = c["statistics"]
            row.append(
                f"{s['miss_m']['mean']:.2f} / {s['max_of_100']['median_m']:.1f} / "
                f"{100 * s['heading_error']['share_over_30_deg']:.1f} / {n_over_90(c)}"
            )
        print(f"| {key[0]} | {mode_name(key[1])} | " + " | ".join(row) + " |")


def heading(path):
    for key, c in cells(path).items():
        if key[1] != "lateral-longitudinal":
            continue
        for r in c["landings"]:
            if not r["failed"] and r["heading_error_deg"] > 90.0:
                print(f"{key[0]} run {r['run']}: {r['miss_m']:.1f} m, "
                      f"{r['heading_error_deg']:.0f}° off, {r['touchdown_horizontal_mps']:.1f} m/s")


def paired(off_path, on_path):
    off, on = cells(off_path), cells(on_path)
    for key, c in on.items():
        a = {r["run"]: r for r in off[key]["landings"] if not r["failed"]}
        b = {r["run"]: r for r in c["landings"] if not r["failed"]}
        runs = sorted(set(a) & set(b))
        d = [b[r]["miss_m"] - a[r]["miss_m"] for r in runs]
        n = len(d)
        mean_d = sum(d) / n
        sd = (sum((x - mean_d) ** 2 for x in d) / (n - 1)) ** 0.5
        t = mean_d / (sd / n ** 0.5) if sd > 0 else 0.0
        so, sn = off[key]["statistics"], c["statistics"]
        print(f"{key[0]} {mode_name(key[1])}: {so['miss_m']['mean']:.2f} → "
              f"{sn['miss_m']['mean']:.2f} m (t {t:+.1f}, {sum(1 for x in d if x != 0)} changed), "
              f"along {so['along_track']['mean_m']:+.2f} → {sn['along_track']['mean_m']:+.2f} m, "
              f"max/100 {so['max_of_100']['median_m']:.1f} → {sn['max_of_100']['median_m']:.1f}, "
              f"td {so['touchdown_horizontal_mps']['mean']:.2f}/{so['touchdown_vertical_mps']['mean']:.2f}"
              f" → {sn['touchdown_horizontal_mps']['mean']:.2f}/{sn['touchdown_vertical_mps']['mean']:.2f},"
              f" >90° {n_over_90(off[key])} → {n_over_90(c)}")


if __name__ == "__main__":
    if len(sys.argv) < 3 or sys.argv[1] not in ("goal", "ablation", "heading", "paired"):
        sys.exit(__doc__)
    {"goal": lambda a: goal(a[0]), "ablation": ablation, "heading": lambda a: heading(a[0]),
     "paired": lambda a: paired(a[0], a[1])}[
        sys.argv[1]
    ](sys.argv[2:])
