# Benchmarks: see issue 5 (polyhit-bench).
