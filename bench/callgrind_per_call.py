#!/usr/bin/python3
"""Instructions per call, from a callgrind profile: for each function whose name matches
PATTERN (a Python regex), its inclusive Ir, the calls made to it, and their ratio.

    valgrind --tool=callgrind --callgrind-out-file=cg.out build/bin/polyhit-bench \\
        --benchmark_filter='^tri/moller_trumbore/avx2/packets/hit-heavy/coherent/K:1$' \\
        --benchmark_min_time=0.01
    bench/callgrind_per_call.py cg.out '^void polyhit::detail::run_triangles'

The benchmark's iteration count depends on the time it measures, so two builds' totals
do not compare; Ir per call of the kernel entry (one call per batch of rays) does. This
is how the README's instruction counts of A/B changes are taken (AVX2; callgrind has no
AVX-512).
"""
import re
import subprocess
import sys


def calls_by_name(path):
    """Calls into each function, summed over its callers (the cfn= / calls= records)."""
    names, calls, target = {}, {}, None
    with open(path) as f:
        for line in f:
            m = re.match(r'^(c?fn)=\((\d+)\)(?: (.*))?$', line.rstrip('\n'))
            if m:
                kind, ident, name = m.groups()
                if name:
                    names[ident] = name
                target = ident if kind == 'cfn' else None
                continue
            m = re.match(r'^calls=(\d+)', line)
            if m and target is not None:
                calls[target] = calls.get(target, 0) + int(m.group(1))
    out = {}
    for ident, n in calls.items():
        if ident in names:
            out[names[ident]] = out.get(names[ident], 0) + n
    return out


def inclusive_ir(path):
    """(name, inclusive Ir) from callgrind_annotate, the object file's suffix removed."""
    text = subprocess.run(['callgrind_annotate', '--inclusive=yes', '--threshold=100', path],
                          capture_output=True, text=True, check=True).stdout
    for line in text.split('\n'):
        m = re.match(r'^\s*([\d,]+) \([^)]*\)\s+\S*?:(.*)$', line)
        if m:
            yield re.sub(r' \[[^]]*\]$', '', m.group(2).strip()), int(m.group(1).replace(',', ''))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    path, pattern = sys.argv[1], re.compile(sys.argv[2])
    calls = calls_by_name(path)
    found = False
    for name, ir in inclusive_ir(path):
        if not pattern.search(name):
            continue
        found = True
        n = calls.get(name)
        per_call = f'{ir / n:,.0f}' if n else '-'
        print(f'{ir:>15,} Ir  {n if n else "-":>8} calls  {per_call:>14} per call  {name[:140]}')
    if not found:
        sys.exit(f'callgrind_per_call: no function matches {sys.argv[2]!r} in {path}')


if __name__ == '__main__':
    main()
