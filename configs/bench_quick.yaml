# The benchmark suite on its quick profile (within 15 minutes on 2 cores): every contender,
# task and seed of bench.yaml, with 4096-step budgets, 10 s obstacle episodes and two
# robustness conditions. A smoke run of the pipeline, not a result.
#   amos bench configs/bench_quick.yaml --out runs/bench_quick
base: bench.yaml
name: bench_quick
profile: quick
