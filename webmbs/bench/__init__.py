"""Benchmarks: the benchmark cases, the compiled floor, and the two-core study runs."""
