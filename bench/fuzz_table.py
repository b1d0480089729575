#!/usr/bin/env python3
"""A Markdown summary of a `polyhit fuzz --json` file: per test and workload, rays,
polyhit's and Embree's errors against the exact oracle, agreement, t error and cracks.
Every ISA gives the same results (cross_isa_mismatch is checked), so one ISA is shown."""
import json
import os
import sys


WORKLOADS = ["uniform", "hit-heavy", "miss-heavy", "edge", "vertex", "grazing", "far", "degenerate", "invalid"]
MODES = ["default", "robust"]


def errors(e):
    return f"{e['false_hit']} / {e['false_miss']} / {e['wrong_prim']}"


def ours(r):
    """polyhit's columns of a row: the same rays in either Embree mode give the same ones."""
    o, t = r["ours_vs_exact"], r["t_ulps"]
    wt = f"{r['cracks']} / {r['double_hits']}" if r.get("cracks") is not None else "-"
    return [errors(o), str(r["clear_wrong"]), f"{t['median']} / {t['p99']}", wt]


def main():
    path = sys.argv[1]
    with open(path) as f:
        j = json.load(f)
    isa = j.get("best_isa", "avx512")
    rows = [r for r in j["rows"] if r["isa"] == isa and "skipped" not in r]
    mismatch = sum(r.get("cross_isa_mismatch", 0) for r in j["rows"] if "skipped" not in r)
    print(f"Embree {j['embree']['mode']} mode, API {j['embree']['api']}; {j['rays_per_workload']} rays per workload; "
          f"rows of ISA {isa} (cross-ISA mismatches over all ISAs: {mismatch}); pass: {j['pass']}")
    print()
    print("| test | workload | ours fh / fm / wp | Embree fh / fm / wp | agree (clear rays) | boundary | t ulps p50 / p99 | cracks / doubles |")
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for r in rows:
        fh_fm_wp, _, ulps, wt = ours(r)
        print(f"| {r['test']} | {r['workload']} | {fh_fm_wp} | {errors(r['embree_vs_exact'])} | "
              f"{100 * r['agreement_away_from_boundary']:.3f}% | {r['disagree']['boundary']} | {ulps} | {wt} |")


def merged_tables(directory):
    """The tables of a run split by workload (bench/fuzz_long.sh): DIR/<mode>/<workload>.json.
    {key: (title, header, lines)}: `fuzz` (per workload and test, polyhit and both Embree
    modes against the oracle, best ISA's rows) and `fuzz_runs` (per mode: workloads done,
    rays, mismatches over every ISA and model, exit status, commits)."""
    runs = {}
    for mode in MODES:
        for wl in WORKLOADS:
            path = os.path.join(directory, mode, wl + ".json")
            if os.path.exists(path):
                with open(path) as f:
                    runs[mode, wl] = json.load(f)
    # the commit of each workload's JSON: its last line in runs.log (a re-run replaces it)
    commit_of = {}
    log = os.path.join(directory, "runs.log")
    if os.path.exists(log):
        with open(log) as f:
            for line in f:
                c, mode, wl = line.split()[:3]
                commit_of[mode, wl] = c
    commits = {}
    for (mode, wl), c in commit_of.items():
        if (mode, wl) in runs:
            commits.setdefault(mode, set()).add(c)
    lines = []
    for wl in WORKLOADS:
        done = [m for m in MODES if (m, wl) in runs]
        if not done:
            continue
        by_test = {m: {r["test"]: r for r in runs[m, wl]["rows"]
                       if r["isa"] == runs[m, wl]["best_isa"] and r["workload"] == wl and "skipped" not in r}
                   for m in done}
        for test in sorted(by_test[done[0]]):
            cols = ours(by_test[done[0]][test])
            for m in done[1:]:
                if ours(by_test[m][test]) != cols:
                    raise SystemExit(f"{directory}: {wl}/{test}: polyhit's figures differ between Embree modes")
            emb = [errors(by_test[m][test]["embree_vs_exact"]) if m in by_test else "not run yet" for m in MODES]
            lines.append([wl, test] + cols + emb)
    header = ["workload", "test", "polyhit fh / fm / wp", "clear wrong", "t ulps p50 / p99", "cracks / doubles",
              "Embree default fh / fm / wp", "Embree robust fh / fm / wp"]
    summary = []
    for m in MODES:
        mine = [runs[m, wl] for wl in WORKLOADS if (m, wl) in runs]
        rows = [r for j in mine for r in j["rows"] if "skipped" not in r]
        summary.append([m, f"{len(mine)} of {len(WORKLOADS)}", f"{sum(j['rays_per_workload'] for j in mine):,}",
                        str(sum(r["cross_isa_mismatch"] for r in rows)), str(sum(r["model_mismatch"] for r in rows)),
                        ", ".join(sorted({r["isa"] for r in rows})) or "-",
                        "-" if not mine else ("pass" if all(j["pass"] for j in mine) else "FAIL"),
                        ", ".join(sorted(commits.get(m, []))) or "-"])
    return {"fuzz": ("the fuzz against Embree and the oracle", header, lines),
            "fuzz_runs": ("the fuzz's runs", ["Embree mode", "workloads", "rays", "cross-ISA mismatches",
                                              "model mismatches", "ISAs", "exit", "commit"], summary)}


if __name__ == "__main__":
    if len(sys.argv) > 1 and os.path.isdir(sys.argv[1]):
        import ratios  # noqa: E402
        for _, (title, header, lines) in merged_tables(sys.argv[1]).items():
            print("\n".join(ratios.markdown_table(header, lines)) + "\n")
    else:
        main()
