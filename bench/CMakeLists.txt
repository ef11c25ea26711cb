# Benchmarks arrive with the first performance targets (see bench/README.md).
