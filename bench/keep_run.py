#!/usr/bin/env python3
"""Keeps a `make bench` run in git: prunes its JSON to the rows the README's tables read,
and refuses to write unless every table of the pruned run equals that of the whole run.

    bench/keep_run.py build/bench.json bench/results/bench-<date>/bench.json

A whole run is ~15 MB (every ISA, layout and repetition); the tables need, per case, only
the fastest repetition of the fastest layout (per ISA), Embree's fastest API, and the
roofline/ and scene-model rows. The pruned file is Google Benchmark's format, so
ratios.py and readme_tables.py read it as they read the whole run.
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import ratios  # noqa: E402


def group(parts):
    """The case a row competes in (the rows of one group differ only in what the tables
    take the best of), or None for a row that no table reads."""
    fam = parts[0]
    if fam == "tri" and len(parts) >= 7:
        return ("tri", parts[1], parts[2]) + tuple(parts[4:7])  # best layout per ISA
    if fam == "poly" and len(parts) >= 5:
        return tuple(parts[:5])
    if fam in ("embree", "embree_poly") and len(parts) >= 4 and parts[2] == "default":
        return (fam,) + tuple(parts[3:])  # best API per case
    if fam == "roofline":
        return tuple(parts)
    if fam == "model" and parts[-2:] == ["hit-heavy", "incoherent"]:
        return tuple(parts)
    return None


def prune(rows):
    best = {}
    for parts, b in ratios.one_thread(rows):
        g = group(parts)
        if g is not None and (g not in best or ratios.speed(b) > ratios.speed(best[g])):
            best[g] = b
    return {b.get("run_name", b["name"]): b for b in best.values()}


def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    src, dst = sys.argv[1:]
    context, rows = ratios.load(src)
    kept = prune(rows)
    whole, pruned = ratios.tables(rows), ratios.tables(kept)
    if whole != pruned:
        differ = sorted(k for k in set(whole[0]) | set(pruned[0]) if whole[0].get(k) != pruned[0].get(k))
        raise SystemExit(f"keep_run: the pruned run would change table(s) {differ or ['crossover']}; nothing written")
    os.makedirs(os.path.dirname(os.path.abspath(dst)), exist_ok=True)
    tmp = dst + ".tmp"
    with open(tmp, "w") as f:
        json.dump({"context": context, "benchmarks": sorted(kept.values(), key=lambda b: b["name"])}, f, indent=1)
        f.write("\n")
    os.replace(tmp, dst)  # whole or nothing
    print(f"keep_run: {len(kept)} of {len(rows)} cases kept in {dst}; {len(whole[0])} tables unchanged")


if __name__ == "__main__":
    main()
