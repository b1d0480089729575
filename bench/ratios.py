#!/usr/bin/env python3
"""Ratios against Embree from one polyhit-bench JSON run (Google Benchmark's format).

Prints, per triangle test, its best (ISA, layout) against Embree's fastest API in
default mode on the same scene and rays, at K = 1, 16, 256, for hit-heavy and
miss-heavy rays, and the K at which Embree's BVH overtakes brute force; and, where
the run has the roofline/ family, the core's pace per kind of op and each test's share
of the plain FMA Moller-Trumbore loop; the exact tests against their float references;
and issue 13's targets, each figure against its target. With --markdown, prints the
tables as Markdown.
"""
import json
import sys
from collections import defaultdict


def speed(b):
    return b.get("rays_per_s", b.get("points_per_s", 0))


def load(path):
    """(context, rows by name). With repetitions, the fastest one: the machine is shared,
    and interleaved repetitions (--benchmark_enable_random_interleaving) see its slow
    spells at different times, so the best of them is the steadiest figure."""
    with open(path) as f:
        data = json.load(f)
    rows = {}
    for b in data["benchmarks"]:
        if b.get("run_type") == "aggregate":
            continue
        name = b.get("run_name", b["name"])
        if name not in rows or speed(b) > speed(rows[name]):
            rows[name] = b
    return data.get("context", {}), rows


def rate(rows, name, counter="rays_per_s"):
    b = rows.get(name)
    return b[counter] if b and counter in b else None


def one_thread(rows):
    """(name's parts, row) for each one-thread case, without its threads:1 suffix."""
    for name, b in rows.items():
        p = name.split("/")
        if p[-1].startswith("threads:"):
            if p[-1] != "threads:1":
                continue
            p = p[:-1]
        yield p, b


def markdown_table(header, lines):
    """The table as Markdown lines."""
    return (["| " + " | ".join(header) + " |", "|" + " --- |" * len(header)] +
            ["| " + " | ".join(c) + " |" for c in lines])


def table(header, lines, markdown):
    if markdown:
        print("\n".join(markdown_table(header, lines)))
    else:
        print("  ".join(f"{h:>18}" for h in header))
        for c in lines:
            print("  ".join(f"{x:>18}" for x in c))


def roofline(rows):
    """The roofline/ family: pipes, and tests/s against the plain loop (coherent rays), as
    {key: (title, header, lines)}."""
    pipes = {n.split("/")[3]: b["zmm_ops_per_s"] for n, b in rows.items()
             if n.startswith("roofline/pipes/") and "zmm_ops_per_s" in b}
    if not pipes:
        return {}
    names = {"add": "add", "mul": "mul", "fma": "fma", "add_mul": "add and mul, alternating",
             "cmp_blend": "compare into a mask, then blend (both counted)", "permute": "permute",
             "mul_cmp": "mul, and compare then blend, alternating (all counted)",
             "add_cmp": "add, and compare then blend, alternating (all counted)"}
    order = [op for op in names if op in pipes] + sorted(op for op in pipes if op not in names)
    out = {"pace": ("the core's pace: independent chains of one 16-lane op (G ops/s)",
                    ["op", "G ops/s"], [[names.get(op, op), f"{pipes[op] / 1e9:.2f}"] for op in order])}
    cases = [(wl, k) for wl in ("hit-heavy", "miss-heavy") for k in ("16", "256")]
    plain = {c: rate(rows, f"roofline/plain_mt/avx512/{c[0]}/coherent/K:{c[1]}", "tests_per_s") for c in cases}
    best = defaultdict(float)
    for p, b in one_thread(rows):
        if p[0] != "tri":
            continue
        if len(p) >= 7 and p[5] == "coherent" and p[6].startswith("K:") and "tests_per_s" in b:
            key = (p[1], p[4], p[6][2:])
            best[key] = max(best[key], b["tests_per_s"])
    header = ["test"] + [f"{wl} K={k} ({plain[(wl, k)] / 1e9:.2f} G)" if plain[(wl, k)] else f"{wl} K={k}"
                         for wl, k in cases]
    lines = []
    for t in sorted({k[0] for k in best}):
        cells = [t]
        for wl, k in cases:
            ours, theirs = best.get((t, wl, k)), plain[(wl, k)]
            cells.append(f"{ours / 1e9:.2f} G = {ours / theirs:.2f}x" if ours and theirs else "-")
        lines.append(cells)
    out["plain_mt"] = ("tests/s against the plain FMA Moller-Trumbore loop (coherent rays; its G tests/s in the header)",
                       header, lines)
    return out


def exact_ratios(rows):
    """The exact tests against their float references in the same run (issue targets:
    triangles >= 0.75x moller_trumbore, polygons >= 0.66x crossing on octagons), tests/s,
    each at its fastest ISA and layout."""
    best = defaultdict(float)
    for p, b in one_thread(rows):
        r = b.get("tests_per_s")
        if r is None:
            continue
        if p[0] == "tri" and len(p) >= 7:
            key = ("tri", p[1], p[4], p[5], p[6])
        elif p[0] == "poly" and len(p) >= 5:
            key = ("poly", p[1], p[3], "incoherent", p[4])
        else:
            continue
        best[key] = max(best[key], r)
    lines = []
    for kind, ref in (("tri", "moller_trumbore"), ("poly", "crossing")):
        for key in sorted(k for k in best if k[0] == kind and k[1] == "exact"):
            theirs = best.get((kind, ref) + key[2:], 0.0)
            if theirs:
                lines.append([f"{kind} {key[2]} {key[3]} {key[4]}", f"{best[key] / 1e6:.0f}M",
                              f"{theirs / 1e6:.0f}M", f"{best[key] / theirs:.2f}x {ref}"])
    if not lines:
        return {}
    return {"exact": ("exact against its float reference (tests/s, fastest ISA and layout each)",
                      ["case", "exact", "reference", "ratio"], lines)}


# Issue 13's targets (AVX-512, one core, one run). Kernels, G tests/s on coherent rays:
# (K = 256, hit- and miss-heavy; K = 16), None where the issue sets none.
KERNEL_TARGETS = {"moller_trumbore": (4.0, 3.5), "halfspace": (3.5, 3.0),
                  "watertight": (3.0, 2.6), "barycentric": (2.0, None)}
# `winding` on octagons ">= 2x today's speed": on the day the issue was filed (README of
# 2026-12-13) `crossing` ran at 3.0x Embree's fans on hit-heavy octagons and 3.7x
# `winding`, so `winding` at 3.0 / 3.7 = 0.81x the fans; twice that, as a ratio to the fans
# of the same run, carries over to any machine.
WINDING_FILED = 3.0 / 3.7


def targets(rows):
    """Issue 13's targets from one run: each figure, its target, and whether it is met, as
    {"targets": (title, header, lines)}; {} when the run lacks the cases."""
    tests, rays = defaultdict(float), defaultdict(float)  # best AVX-512 layout per case
    octagons = defaultdict(float)  # best AVX-512 polygon test per (test, workload), rays/s
    embree, fans = defaultdict(float), defaultdict(float)  # Embree's fastest API, default mode
    for p, b in one_thread(rows):
        if p[0] == "tri" and len(p) >= 7 and p[2] == "avx512":
            key = (p[1], p[4], p[5], p[6][2:])
            tests[key] = max(tests[key], b.get("tests_per_s", 0.0))
            rays[key] = max(rays[key], b.get("rays_per_s", 0.0))
        elif p[0] == "embree" and len(p) >= 6 and p[2] == "default":
            key = (p[3], p[4], p[5][2:])
            embree[key] = max(embree[key], b.get("rays_per_s", 0.0))
        elif p[0] == "poly" and len(p) >= 5 and p[2] == "avx512" and p[4] == "n:8":
            octagons[(p[1], p[3])] = max(octagons[(p[1], p[3])], b.get("rays_per_s", 0.0))
        elif p[0] == "embree_poly" and len(p) >= 5 and p[2] == "default" and p[4] == "n:8":
            fans[p[3]] = max(fans[p[3]], b.get("rays_per_s", 0.0))
    plain = {(wl, k): rate(rows, f"roofline/plain_mt/avx512/{wl}/coherent/K:{k}", "tests_per_s")
             for wl in ("hit-heavy", "miss-heavy") for k in ("16", "256")}
    lines = []

    def row(what, target, measured, ok, extra="-"):
        lines.append([what, target, measured, extra, "met" if ok else "short"])

    for t, (at256, at16) in KERNEL_TARGETS.items():
        for k, goal in (("256", at256), ("16", at16)):
            for wl in ("hit-heavy", "miss-heavy"):
                got = tests.get((t, wl, "coherent", k))
                if goal is None or not got:
                    continue
                ref = plain.get((wl, k))
                row(f"`{t}`, K = {k}, {wl} coherent", f">= {goal:.1f} G tests/s", f"{got / 1e9:.2f} G",
                    got >= goal * 1e9, f"{got / ref:.2f}x the plain loop" if ref else "-")
    for k in ("1", "4", "16", "64", "256"):
        for wl in ("hit-heavy", "miss-heavy"):
            coh, inc = (tests.get(("watertight", wl, c, k)) for c in ("coherent", "incoherent"))
            # the same ratio for a test with no axes says what the rays cost by themselves
            mt = [tests.get(("moller_trumbore", wl, c, k)) for c in ("coherent", "incoherent")]
            if coh and inc:
                row(f"`watertight`, K = {k}, {wl}: incoherent (mixed axes) / coherent", ">= 0.8x",
                    f"{inc / coh:.2f}x", inc >= 0.8 * coh, f"{inc / 1e9:.2f} / {coh / 1e9:.2f} G tests/s" +
                    (f"; `moller_trumbore` {mt[1] / mt[0]:.2f}x" if all(mt) else ""))
    for coh in ("coherent", "incoherent"):
        for wl in ("hit-heavy", "miss-heavy"):
            best = max(((r, t) for (t, w, c, k), r in rays.items() if (w, c, k) == (wl, coh, "1")), default=None)
            theirs = embree.get((wl, coh, "1"))
            if best and theirs:
                row(f"best test, K = 1, {wl} {coh}: / Embree's fastest API", ">= 20x", f"{best[0] / theirs:.1f}x",
                    best[0] >= 20 * theirs, f"`{best[1]}` {best[0] / 1e6:,.0f} M / {theirs / 1e6:.1f} M rays/s")
    for t, wl, goal in (("crossing", "hit-heavy", 5.0), ("crossing", "miss-heavy", 2.0),
                        ("winding", "hit-heavy", 2 * WINDING_FILED)):
        ours, theirs = octagons.get((t, wl)), fans.get(wl)
        if ours and theirs:
            row(f"`{t}`, octagons, {wl}: / Embree's fans" + (f" (2x the filing day's {WINDING_FILED:.2f}x)" if t == "winding" else ""),
                f">= {goal:.2f}x", f"{ours / theirs:.2f}x", ours >= goal * theirs,
                f"{ours / 1e6:.1f} M / {theirs / 1e6:.1f} M rays/s")
    if not lines:
        return {}
    return {"targets": ("issue 13's targets (AVX-512, one core, this run)",
                        ["figure", "target", "measured", "beside it", ""], lines)}


MODELS = ("soup", "blocks", "embree", "auto")
MODEL_TESTS = ("watertight", "moller_trumbore", "barycentric", "halfspace")
MODEL_KS = (1, 16, 256, 4096, 65536, 1000000)


def embree_best(rays, scene, tail="hit-heavy/incoherent"):
    """(rays/s, api) of Embree's fastest API in default mode on a scene (spot, K:<k>), from
    {name: rays/s}; (0, "") when the run has none."""
    found = [(r, n.split("/")[1]) for n, r in rays.items()
             if n.startswith("embree/") and n.endswith(f"/default/{scene}/{tail}")]
    return max(found, default=(0.0, ""))


def models(rows, tail="hit-heavy/incoherent"):
    """The scene models (model/ family) against Embree's native triangles in default mode,
    fastest API, M rays/s: on spot per test (models_spot), and on the generated soups per K,
    watertight / moller_trumbore (models_k)."""
    rays = {"/".join(p): b["rays_per_s"] for p, b in one_thread(rows) if "rays_per_s" in b}

    def mr(x):  # three significant figures, in M
        x /= 1e6
        return "-" if x < 0.01 else f"{x:,.0f}" if x >= 100 else f"{x:.1f}" if x >= 10 else f"{x:.2f}"

    out = {}
    emb, api = embree_best(rays, "spot", tail)
    spot = []
    for t in MODEL_TESTS:
        r = {m: rays.get(f"model/{m}/{t}/spot/{tail}", 0.0) for m in MODELS}
        if not any(r.values()):
            continue
        spot.append([f"`{t}`"] + [mr(r[m]) for m in MODELS] +
                    [mr(emb), f"{r['embree'] / emb:.2f}x" if r["embree"] and emb else "-"])
    if spot:
        out["models_spot"] = ("scene models on spot, M rays/s",
                              ["test"] + list(MODELS) + [f"Embree default, fastest API (`rtcIntersect{api}`)",
                                                         "embree model / Embree"], spot)
    per_k = []
    for k in MODEL_KS:
        cells = [f"{k:,}"]
        for m in MODELS[:3]:
            pair = [rays.get(f"model/{m}/{t}/K:{k}/{tail}", 0.0) for t in MODEL_TESTS[:2]]
            cells.append(" / ".join(mr(x) for x in pair) if any(pair) else "-")
        cells.append(mr(embree_best(rays, f"K:{k}", tail)[0]))
        if any(c != "-" for c in cells[1:]):
            per_k.append(cells)
    if per_k:
        out["models_k"] = ("scene models on K generated triangles, M rays/s, watertight / moller_trumbore",
                           ["K"] + list(MODELS[:3]) + ["Embree default, fastest API"], per_k)
    return out


def tables(rows):
    """Every table of the run, as {key: (title, header, lines)}: coherent, incoherent (where the
    run has such rays), pace, plain_mt (the roofline/ family), exact, models_spot and models_k
    (the model/ family); and the crossover lines."""
    # best polyhit and best embree per (test, workload, coherence, K), by rays/s
    best = defaultdict(lambda: (0.0, ""))
    embree = defaultdict(lambda: (0.0, ""))
    for p, b in one_thread(rows):
        r = b.get("rays_per_s")
        if r is None:
            continue
        if p[0] == "tri":
            test, isa, layout, wl, coh, k = p[1:7]
            key = (test, wl, coh, k)
            if r > best[key][0]:
                best[key] = (r, f"{isa}/{layout}")
        elif p[0] == "embree" and p[2] == "default":
            api, _, wl, coh, k = p[1:6]
            key = (wl, coh, k)
            if r > embree[key][0]:
                embree[key] = (r, api)
    tests = sorted({k[0] for k in best})
    out = {}
    for coh in ("coherent", "incoherent"):
        if not any(k[1] == coh for k in embree):
            continue  # this run has no such rays (make report benches coherent rays only)
        header = ["test"] + [f"{wl} K={k}" for wl in ("hit-heavy", "miss-heavy") for k in ("1", "16", "256")]
        lines = []
        for t in tests:
            cells = [t]
            for wl in ("hit-heavy", "miss-heavy"):
                for k in ("1", "16", "256"):
                    ours, how = best[(t, wl, coh, f"K:{k}")]
                    theirs, api = embree[(wl, coh, f"K:{k}")]
                    cells.append(f"{ours / theirs:.2f}x" if theirs else "-")
            lines.append(cells)
        out[coh] = (f"{coh} rays", header, lines)
    # crossover: the smallest K where Embree's fastest API beats every polyhit test
    crossover = []
    for wl in ("hit-heavy", "miss-heavy"):
        cross = None
        for k in ("1", "4", "16", "64", "256"):
            ours = max((best[(t, wl, "coherent", f"K:{k}")][0] for t in tests), default=0.0)
            theirs = embree[(wl, "coherent", f"K:{k}")][0]
            if theirs > ours:
                cross = k
                break
        crossover.append(f"- {wl}: " + (f"K = {cross}" if cross else "not within K <= 256"))
    out.update(roofline(rows))
    out.update(exact_ratios(rows))
    out.update(targets(rows))
    out.update(models(rows))
    return out, crossover


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    markdown = "--markdown" in sys.argv
    ctx, rows = load(args[0] if args else "build/bench.json")
    print(f"# polyhit vs Embree (default mode, fastest API), rays/s ratios; {ctx.get('date', '')}, "
          f"{ctx.get('num_cpus', '?')} x {ctx.get('mhz_per_cpu', '?')} MHz, best ISA {ctx.get('polyhit_best_isa', '?')}")
    out, crossover = tables(rows)
    for key in ("coherent", "incoherent"):
        if key in out:
            title, header, lines = out[key]
            print(f"\n## {title}")
            table(header, lines, markdown)
    print("\n## where Embree's BVH overtakes brute force (coherent rays)")
    print("\n".join(crossover))
    for key in ("pace", "plain_mt", "exact", "targets"):
        if key in out:
            title, header, lines = out[key]
            print(f"\n## {title}")
            table(header, lines, markdown)


if __name__ == "__main__":
    main()
