#!/usr/bin/env python3
"""A Markdown summary of a `polyhit fuzz --json` file: per test and workload, rays,
polyhit's and Embree's errors against the exact oracle, agreement, t error and cracks.
Every ISA gives the same results (cross_isa_mismatch is checked), so one ISA is shown."""
import json
import sys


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
        o, e, d, t = r["ours_vs_exact"], r["embree_vs_exact"], r["disagree"], r["t_ulps"]
        wt = f"{r['cracks']} / {r['double_hits']}" if r.get("cracks") is not None else "-"
        print(f"| {r['test']} | {r['workload']} | {o['false_hit']} / {o['false_miss']} / {o['wrong_prim']} | "
              f"{e['false_hit']} / {e['false_miss']} / {e['wrong_prim']} | {100 * r['agreement_away_from_boundary']:.3f}% | "
              f"{d['boundary']} | {t['median']} / {t['p99']} | {wt} |")


if __name__ == "__main__":
    main()
