# Benchmarks are programs of their own; scripts/bench runs them.
