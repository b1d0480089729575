#!/usr/bin/env python3
"""Regenerates the README's figure tables from the bench JSON that computed them.

Each generated table sits between two markers naming its table (a key of ratios.tables)
and the run it comes from:

    <!-- table: pace from report/data/bench.json -->
    | op | G ops/s |
    ...
    <!-- /table -->

`make readme` rewrites every such block whose JSON exists (a table whose run is absent
keeps its last figures, and is named on stderr). With --check it changes nothing and
exits 1 if a block differs from what its JSON gives; --committed looks only at the runs
kept in git. A source that is a directory is a fuzz run split by workload
(bench/fuzz_long.sh, bench/fuzz_table.py). The prose around a table quotes
some of its figures; read it again after a rewrite.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import fuzz_table  # noqa: E402
import ratios  # noqa: E402

# Runs kept in git (the others, in build/ and report/, are each machine's own): a ctest
# checks their tables with --check --committed.
COMMITTED = "bench/results/"
BLOCK = re.compile(r"(<!-- table: (\w+) from (\S+) -->\n)(.*?)(<!-- /table -->)", re.S)


def main():
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    check = "--check" in sys.argv
    readme = args[0] if args else "README.md"
    root = os.path.dirname(os.path.abspath(readme))
    with open(readme) as f:
        text = f.read()
    cache, stale, missing, checked = {}, [], [], []

    committed_only = "--committed" in sys.argv

    def render(m):
        key, source = m.group(2), m.group(3)
        path = os.path.join(root, source)
        if committed_only and not source.startswith(COMMITTED):
            return m.group(0)
        if not os.path.exists(path):
            missing.append(f"{key} ({source})")
            return m.group(0)
        if path not in cache:
            # a directory is a fuzz run split by workload (bench/fuzz_long.sh)
            cache[path] = (fuzz_table.merged_tables(path) if os.path.isdir(path)
                           else ratios.tables(ratios.load(path)[1])[0])
        tables = cache[path]
        if key not in tables:
            raise SystemExit(f"{readme}: table '{key}': {source} has no such table")
        _, header, lines = tables[key]
        checked.append(key)
        body = "\n".join(ratios.markdown_table(header, lines)) + "\n"
        if body != m.group(4):
            stale.append(key)
        return m.group(1) + body + m.group(5)

    new = BLOCK.sub(render, text)
    for k in missing:
        print(f"readme_tables: no run for table {k}; left as it is", file=sys.stderr)
    if check:
        for k in stale:
            print(f"readme_tables: table {k} differs from its run", file=sys.stderr)
        print(f"readme_tables: {len(checked)} table(s) checked, {len(stale)} differ from their runs")
        return 1 if stale else 0
    if new != text:
        tmp = readme + ".tmp"
        with open(tmp, "w") as f:
            f.write(new)
        os.replace(tmp, readme)  # whole or nothing
    print(f"readme_tables: {len(stale)} table(s) rewritten" + (f": {', '.join(stale)}" if stale else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
