#!/usr/bin/python3
"""Charts of speed against accuracy, from one bench, fuzz and sweep run.

Reads Google Benchmark JSON (polyhit-bench), `polyhit fuzz --json` files (default and
robust Embree mode) and a `polyhit sweep --json` file; writes PNG and SVG to the output
folder:
  speed_vs_accuracy   throughput (bench) against wrong decisions per million rays on the
                      adversarial fuzz workloads, with the Pareto front; triangles and
                      polygons, hit-heavy and miss-heavy
  throughput_vs_k     each triangle test and Embree's fastest API against K
  hit_vs_miss         each test's throughput on hit-heavy beside miss-heavy
  sweep_<name>        one per sweep: a curve per test, Embree's for comparison

Run with Debian's /usr/bin/python3 (it has matplotlib).
usage: chart.py --bench B.json --fuzz-triangles D.json R.json --fuzz-polygons D.json R.json
                --sweep S.json --out report/
"""
import argparse
import json
import os
import re
from collections import defaultdict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402

import ratios  # noqa: E402

ADVERSARIAL = ("edge", "vertex", "grazing", "far")
TRI_TESTS = ("barycentric", "halfspace", "moller_trumbore", "watertight", "exact")
POLY_TESTS = ("winding_angle", "winding", "crossing", "halfspace", "fan_barycentric", "exact")
ISA_MARKERS = {"scalar": "o", "sse4_2": "s", "avx2": "^", "avx512": "D"}
COLOURS = {t: c for t, c in zip(TRI_TESTS + POLY_TESTS[:3] + ("fan_barycentric",),
                                ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:cyan",
                                 "tab:purple", "tab:brown", "tab:pink", "tab:olive"))}
COLOURS.update({"embree-default": "black", "embree-robust": "tab:gray"})
KS = (1, 4, 16, 64, 256)


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return "unknown CPU"


def load(path):
    with open(path) as f:
        return json.load(f)


class Bench:
    """tests/s by benchmark name (single-threaded runs only)."""

    def __init__(self, *paths):
        self.context, rows = {}, {}
        for path in paths:  # the fastest repetition of each case, from every file
            if not os.path.exists(path):
                continue
            context, more = ratios.load(path)
            self.context = self.context or context
            rows.update(more)
        self.rate = {}
        self.rays = {}
        for b in rows.values():
            if "tests_per_s" not in b:
                continue
            name = re.sub(r"/threads:1$", "", b.get("run_name", b["name"]))
            if "/threads:" in name:
                continue
            self.rate[name] = b["tests_per_s"]
            if "rays_per_s" in b:
                self.rays[name] = b["rays_per_s"]

    def get(self, name):
        return self.rate.get(name)

    def embree_best(self, prefix, mode, tail):
        """Embree's fastest API for e.g. prefix 'embree', mode 'default', tail 'hit-heavy/coherent/K:16'."""
        found = [(r, n.split("/")[1]) for n, r in self.rate.items()
                 if n.startswith(prefix + "/") and n.endswith("/" + mode + "/" + tail)]
        return max(found) if found else (None, None)


def wrong_per_million(fuzz, test, isa, embree=False):
    """Wrong hit/miss decisions (false hits + false misses) per 10^6 rays over the
    adversarial workloads. A ray aimed at a shared edge that takes the other neighbour
    (wrong_prim) is decided by rounding and harmless to coverage; the report lists it apart."""
    wrong = rays = 0
    for r in fuzz["rows"]:
        if r["workload"] not in ADVERSARIAL or "skipped" in r or r["test"] != test or r["isa"] != isa:
            continue
        e = r["embree_vs_exact" if embree else "ours_vs_exact"]
        wrong += e["false_hit"] + e["false_miss"]
        rays += r["rays"]
    return 1e6 * wrong / rays if rays else None


def log_with_zero(ax, values):
    """A log y axis where zero is drawn on its own level below the smallest nonzero value."""
    nonzero = [v for v in values if v and v > 0]
    floor = (min(nonzero) / 4) if nonzero else 0.1
    ax.set_yscale("log")
    ax.axhline(floor, color="0.6", lw=0.8, ls=":")
    ax.text(1.0, floor, " 0", transform=ax.get_yaxis_transform(), va="center", ha="left", fontsize=8, color="0.3")
    return floor


def pareto(points):
    """Points (x, y) no other point beats on both: more throughput and fewer errors."""
    front = []
    for p in sorted(points, key=lambda p: (-p[0], p[1])):
        if not front or p[1] < front[-1][1]:
            front.append(p)
    return front


def save(fig, out, name):
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=110, bbox_inches="tight")
    plt.close(fig)
    print(f"chart: {os.path.join(out, name)}.png/.svg")


def speed_vs_accuracy(bench, fuzz_tri, fuzz_poly, out, title_tail, k=16, n=8):
    fig, axes = plt.subplots(2, 2, figsize=(13, 10))
    kinds = (("triangles", TRI_TESTS, fuzz_tri, "tri", f"coherent/K:{k}", "embree"),
             ("polygons (octagons)", POLY_TESTS, fuzz_poly, "poly", f"n:{n}", "embree_poly"))
    summary = {}
    for row, (kind, tests, fuzz, prefix, tail, eprefix) in enumerate(kinds):
        for col, wl in enumerate(("hit-heavy", "miss-heavy")):
            ax = axes[row][col]
            pts = []
            for t in tests:
                for isa, marker in ISA_MARKERS.items():
                    name = (f"tri/{t}/{isa}/packets/{wl}/{tail}" if prefix == "tri" else f"poly/{t}/{isa}/{wl}/{tail}")
                    x = bench.get(name)
                    y = wrong_per_million(fuzz[0], t, isa)
                    if x is None or y is None:
                        continue
                    pts.append((x, y, t, isa, marker))
            for mode, fz in (("default", fuzz[0]), ("robust", fuzz[1])):
                x, api = bench.embree_best(eprefix, mode, f"{wl}/{tail}")
                y = wrong_per_million(fz, tests[0], fz["best_isa"], embree=True)
                if x is not None and y is not None:
                    pts.append((x, y, f"embree-{mode}", f"API {api}", "*"))
            if not pts:
                ax.set_visible(False)
                continue
            floor = log_with_zero(ax, [p[1] for p in pts])
            for x, y, t, isa, marker in pts:
                ax.scatter([x], [y if y > 0 else floor], marker=marker, s=110 if marker == "*" else 45,
                           facecolors="none" if y == 0 else COLOURS.get(t, "k"), edgecolors=COLOURS.get(t, "k"),
                           linewidths=1.4, zorder=3)
            front = pareto([(x, y if y > 0 else floor, t, isa) for x, y, t, isa, _ in pts])
            ax.plot([p[0] for p in front], [p[1] for p in front], color="tab:red", lw=1.2, ls="--", alpha=0.7, zorder=2)
            summary[(kind, wl)] = [(p[2], p[3]) for p in front]
            ax.set_xscale("log")
            ax.set_xlabel(f"throughput, ray-{'triangle' if prefix == 'tri' else 'polygon'} tests/s "
                          f"({wl}, {tail.replace('/', ', ')})")
            ax.set_ylabel("false hits + false misses per 10^6 rays\n(fuzz: edge, vertex, grazing, far)")
            ax.set_title(f"{kind}: {wl}")
            ax.grid(True, which="both", alpha=0.3)
            # colour: the test; marker: the ISA (a star: Embree, at its fastest API)
            handles = [Line2D([], [], color=COLOURS[t], marker="o", ls="", label=t) for t in tests]
            handles += [Line2D([], [], color="0.3", marker=m, ls="", mfc="none", label=isa) for isa, m in ISA_MARKERS.items()]
            handles += [Line2D([], [], color=COLOURS[f"embree-{m}"], marker="*", ms=10, ls="", label=f"Embree {m}")
                        for m in ("default", "robust")]
            handles += [Line2D([], [], color="tab:red", ls="--", label="Pareto front")]
            ax.legend(handles=handles, fontsize=7, ncol=2, loc="best")
    fig.suptitle(f"Speed against accuracy (hollow on the 0 line: no wrong decision) — {title_tail}")
    fig.tight_layout()
    save(fig, out, "speed_vs_accuracy")
    return summary


def best_polyhit(bench, test, wl, k):
    """The fastest (ISA, layout) of a triangle test."""
    found = [(r, n) for n, r in bench.rate.items()
             if n.startswith(f"tri/{test}/") and n.endswith(f"/{wl}/coherent/K:{k}")]
    return max(found) if found else (None, None)


def mark_crossover(ax, k, bottom, label):
    """A dashed red line at K = k, if there is one, with `label` up it from bottom()
    (called only then: with no crossover there may be no data to take it from)."""
    if not k:
        return
    ax.axvline(k, color="tab:red", ls="--")
    ax.text(k, bottom(), f"  {label}", color="tab:red", fontsize=8, rotation=90, va="bottom")


def throughput_vs_k(bench, out, title_tail):
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    crossover = {}
    for ax, wl in zip(axes, ("hit-heavy", "miss-heavy")):
        best_ours = {}
        for t in TRI_TESTS:
            ys = [best_polyhit(bench, t, wl, k)[0] for k in KS]
            ax.plot(KS, ys, marker="o", color=COLOURS[t], label=f"{t} (fastest ISA, layout)")
            for k, y in zip(KS, ys):
                if y:
                    best_ours[k] = max(best_ours.get(k, 0), y)
        ys = [bench.embree_best("embree", "default", f"{wl}/coherent/K:{k}")[0] for k in KS]
        ax.plot(KS, ys, marker="*", ms=10, color="black", lw=2, label="Embree default (fastest API)")
        cross = next((k for k, y in zip(KS, ys) if y and y > best_ours.get(k, 0)), None)
        crossover[wl] = cross
        mark_crossover(ax, cross, lambda: min(v for v in ys if v), f"Embree's BVH wins from K = {cross}")
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.set_xticks(KS, [str(k) for k in KS])
        ax.set_xlabel("K, triangles in the soup")
        ax.set_ylabel("ray-triangle tests/s")
        ax.set_title(f"{wl}, coherent rays")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Throughput against K — {title_tail}")
    fig.tight_layout()
    save(fig, out, "throughput_vs_k")
    return crossover


MODEL_KS, MODELS = ratios.MODEL_KS, ratios.MODELS
MODEL_STYLE = {"soup": "tab:blue", "blocks": "tab:orange", "embree": "tab:green", "auto": "tab:purple"}


def embree_best_rays(bench, scene, tail="hit-heavy/incoherent"):
    return ratios.embree_best(bench.rays, scene, tail)[0] or None


def models_vs_k(bench, out, title_tail, tail="hit-heavy/incoherent"):
    """Rays/s against scene size for every scene model and Embree's triangles, log-log;
    the first K where the embree model beats the soup is marked."""
    if not any(n.startswith("model/") for n in bench.rays):
        return {}
    fig, axes = plt.subplots(1, 2, figsize=(13, 5))
    crossover = {}
    for ax, test in zip(axes, ("watertight", "moller_trumbore")):
        series = {}
        for m in MODELS:
            ks = [k for k in MODEL_KS if bench.rays.get(f"model/{m}/{test}/K:{k}/{tail}")]
            ys = [bench.rays[f"model/{m}/{test}/K:{k}/{tail}"] for k in ks]
            series[m] = dict(zip(ks, ys))
            if ks:
                ax.plot(ks, ys, marker="o", color=MODEL_STYLE[m], ls=":" if m == "auto" else "-",
                        label=f"polyhit {m}" + (" (automatic)" if m == "auto" else ""))
        ks = [k for k in MODEL_KS if embree_best_rays(bench, f"K:{k}", tail)]
        ax.plot(ks, [embree_best_rays(bench, f"K:{k}", tail) for k in ks], marker="*", ms=10, color="black",
                lw=2, label="Embree default (fastest API)")
        cross = next((k for k in MODEL_KS if k in series["embree"] and k in series["soup"]
                      and series["embree"][k] > series["soup"][k]), None)
        crossover[test] = cross
        mark_crossover(ax, cross, lambda: min(min(v.values()) for v in series.values() if v),
                       f"embree model beats the soup from K = {cross}")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("K, triangles in the scene")
        ax.set_ylabel("rays/s")
        ax.set_title(f"{test}, {tail} rays")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(f"Scene models: rays/s against scene size — {title_tail}")
    fig.tight_layout()
    save(fig, out, "models_vs_k")
    return crossover


def hit_vs_miss(bench, out, title_tail, k=16):
    fig, ax = plt.subplots(figsize=(11, 5))
    names, hit, miss = [], [], []
    for t in TRI_TESTS:
        h, m = best_polyhit(bench, t, "hit-heavy", k)[0], best_polyhit(bench, t, "miss-heavy", k)[0]
        if h and m:
            names.append(t), hit.append(h), miss.append(m)
    for mode in ("default", "robust"):
        h = bench.embree_best("embree", mode, f"hit-heavy/coherent/K:{k}")[0]
        m = bench.embree_best("embree", mode, f"miss-heavy/coherent/K:{k}")[0]
        if h and m:
            names.append(f"embree-{mode}"), hit.append(h), miss.append(m)
    xs = range(len(names))
    ax.bar([x - 0.2 for x in xs], hit, width=0.4, label="hit-heavy (>= 95% hit)", color="tab:blue")
    ax.bar([x + 0.2 for x in xs], miss, width=0.4, label="miss-heavy (<= 5% hit)", color="tab:orange")
    for x, h, m in zip(xs, hit, miss):
        ax.text(x, max(h, m) * 1.02, f"{m / h:.2f}x", ha="center", fontsize=8)
    ax.set_xticks(list(xs), names, rotation=15)
    ax.set_ylabel(f"ray-triangle tests/s (K = {k}, coherent, fastest ISA and layout)")
    ax.set_title(f"Hit-heavy beside miss-heavy (label: miss/hit) — {title_tail}")
    ax.legend()
    ax.grid(True, axis="y", alpha=0.3)
    save(fig, out, "hit_vs_miss")


SWEEP_METRICS = {
    # sweep: [(y label, function of a record -> value or None)]
    "shared-edges": [("cracks per 10^6 rays", "cracks"), ("double hits per 10^6 rays", "double_hits")],
    "poly-shared-edges": [("cracks per 10^6 rays", "cracks"), ("double hits per 10^6 rays", "double_hits")],
    "grazing": [("wrong decisions per 10^6 rays", "wrong"), ("t error p99, ulps", "ulp99")],
    "magnitude": [("wrong decisions per 10^6 rays", "wrong"), ("t error p99, ulps", "ulp99")],
    "poly-size": [("wrong decisions per 10^6 rays", "wrong"), ("time per ray-polygon test, ns", "ns")],
    "winding-angle-error": [("winding_angle: max distance of the angle sum\nto a whole number of turns, rad", "angle")],
}


def metric(r, what):
    if "refused" in r:
        return None
    per_m = lambda v: None if v is None else 1e6 * v / r["rays"]  # noqa: E731
    if what == "wrong":
        return per_m(r["false_hit"] + r["false_miss"] + r["wrong_prim"])
    if what in ("false_hit", "false_miss", "cracks", "double_hits"):
        return per_m(r[what])
    if what == "ulp99":
        return r["t_ulps"]["p99"]
    if what == "ns":
        return r.get("ns_per_test")
    if what == "angle":
        return r.get("angle_error_rad", {}).get("max")
    raise KeyError(what)


def sweep_charts(sweep, out, title_tail):
    by = defaultdict(list)
    for r in sweep["records"]:
        by[r["sweep"]].append(r)
    isa = sweep["best_isa"]
    made = []
    for name in sweep["sweeps"]:
        recs = [r for r in by[name] if r["embree"] or r["isa"] == isa]
        if not recs:
            continue
        labels = list(dict.fromkeys(r["label"] for r in recs))
        metrics = SWEEP_METRICS.get(name, [("false hits per 10^6 rays", "false_hit"), ("false misses per 10^6 rays", "false_miss")])
        fig, axes = plt.subplots(1, len(metrics), figsize=(6.5 * len(metrics), 4.8), squeeze=False)
        for ax, (ylabel, what) in zip(axes[0], metrics):
            if name == "winding-angle-error":
                # one curve per distance to the boundary, against n
                series = defaultdict(dict)
                for r in recs:
                    if r["test"] == "winding_angle":
                        series[r["distance"]][int(r["value"])] = metric(r, what)
                for dist, pts in sorted(series.items()):
                    ns = sorted(pts)
                    ax.plot(ns, [pts[n] for n in ns], marker="o", label=f"distance {dist:g} of the radius")
                ax.set_xscale("log", base=2)
                ax.set_yscale("log")
                ax.set_xlabel("n, vertices")
            else:
                tests = list(dict.fromkeys(r["test"] for r in recs))
                values = [metric(r, what) for r in recs]
                log = what != "ns"
                floor = log_with_zero(ax, values) if log else None
                for t in tests:
                    pts = {r["label"]: metric(r, what) for r in recs if r["test"] == t}
                    if all(v is None for v in pts.values()):
                        ax.plot([], [], color=COLOURS.get(t, "k"), label=f"{t}: refuses")
                        continue
                    xs = [i for i, l in enumerate(labels) if pts.get(l) is not None]
                    ys = [pts[labels[i]] for i in xs]
                    if log:
                        ys = [y if y > 0 else floor for y in ys]
                    emb = t.startswith("embree")
                    ax.plot(xs, ys, marker="*" if emb else "o", ls="--" if emb else "-", color=COLOURS.get(t, "k"),
                            label=t, alpha=0.85)
                if not log:
                    ax.set_yscale("log")
                ax.set_xticks(range(len(labels)), labels, rotation=45 if len(labels) > 8 else 0, fontsize=8)
                ax.set_xlabel(recs[0]["param"].replace("_", " "))
            ax.set_ylabel(ylabel)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=7)
        rays = recs[0].get("rays", sweep["rays_per_point"])
        fig.suptitle(f"sweep {name} ({rays} rays per point; polyhit on {isa}, every ISA identical) — {title_tail}",
                     fontsize=10)
        fig.tight_layout()
        save(fig, out, "sweep_" + name)
        made.append(name)
    return made


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bench", required=True, nargs="+", help="polyhit-bench JSON files")
    ap.add_argument("--fuzz-triangles", nargs=2, required=True, metavar=("DEFAULT", "ROBUST"))
    ap.add_argument("--fuzz-polygons", nargs=2, required=True, metavar=("DEFAULT", "ROBUST"))
    ap.add_argument("--sweep", required=True)
    ap.add_argument("--out", default="report")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    bench = Bench(*a.bench)
    title_tail = f"{cpu_name()}, best ISA {bench.context.get('polyhit_best_isa', '?')}, one thread"
    fuzz_tri = [load(p) for p in a.fuzz_triangles]
    fuzz_poly = [load(p) for p in a.fuzz_polygons]
    summary = speed_vs_accuracy(bench, fuzz_tri, fuzz_poly, a.out, title_tail)
    crossover = throughput_vs_k(bench, a.out, title_tail)
    hit_vs_miss(bench, a.out, title_tail)
    model_crossover = models_vs_k(bench, a.out, title_tail)
    sweep_charts(load(a.sweep), a.out, title_tail)
    with open(os.path.join(a.out, "charts.json"), "w") as f:
        json.dump({"pareto": {f"{k[0]}/{k[1]}": v for k, v in summary.items()}, "crossover": crossover,
                   "model_crossover": model_crossover}, f, indent=1)


if __name__ == "__main__":
    main()
