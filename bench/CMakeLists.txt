# Google Benchmark binaries, one per module: bench_<module>, built in Release builds only.
# Run them with build/bin/bench_<module>; every figure goes into docs/BENCHMARKS.md.
