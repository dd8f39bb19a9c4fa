#!/usr/bin/env bash
# Issue 22's targets, measured in one session (benches/README.md, "Issue 22, items 3-5"): run
# it on a quiet machine from the repository root, with the release wheel installed in .venv
# (`VIRTUAL_ENV=$PWD/.venv .venv/bin/maturin develop --release`), gcc and valgrind present.
# It prints the load before and after each part; the ratios are the figures, not the times.
set -euo pipefail
PY=${PY:-.venv/bin/python}
OUT=${OUT:-/tmp/issue22}
mkdir -p "$OUT"
load() { echo "# $(date -u '+%F %T UTC') load: $(cut -d' ' -f1-3 /proc/loadavg)"; }

load
# 1. The paper loop against the C loop: instruction counts (load-independent), then criterion.
gcc -O2 -o "$OUT/steering_o2" benches/c_baseline/steering.c -lm
gcc -O3 -march=native -o "$OUT/steering_native" benches/c_baseline/steering.c -lm
cargo bench -p frsmc-core --bench instructions --no-run
BIN=$(ls -t target/release/deps/instructions-* | grep -v '\.d$' | head -1)
for b in "$OUT/steering_o2" "$OUT/steering_native"; do
    valgrind --tool=callgrind --callgrind-out-file="$OUT/cg.$(basename "$b")" "$b" 1 2>&1 | grep Collected
done
valgrind --tool=callgrind --callgrind-out-file="$OUT/cg.paper" "$BIN" paper 1 2>&1 | grep Collected
# The derivative: the count of 20 000 evaluations less that of 10 000, over 10 000.
for n in 10000 20000; do
    valgrind --tool=callgrind --callgrind-out-file="$OUT/cg.remus100.$n" "$BIN" remus100 $n 2>&1 | grep Collected
done
# The RK4 step, scalar and in lanes (SSE2 copy; valgrind 3.19 cannot decode the AVX2 copy):
# the count of 8000 vehicle steps less that of 4000, over 4000.
for w in rk4 rk4_lanes_baseline; do
    for n in 4000 8000; do
        valgrind --tool=callgrind --callgrind-out-file="$OUT/cg.$w.$n" "$BIN" $w $n 2>&1 | grep Collected
    done
done
"$OUT/steering_o2" 51 | head -1
"$OUT/steering_native" 51 | head -1
cargo bench -p frsmc-core --bench core -- --quick steering_60s
# remus100/rk4_step against remus100/rk4_step_lanes4 / 4 (the AVX2 copy where the processor
# has AVX2) and rk4_step_lanes4_baseline / 4 (the SSE2 copy): the lane step's target <= 0.5x.
cargo bench -p frsmc-core --bench vehicle -- --quick remus100
"$OUT/steering_o2" 51 | head -1
load
# 2. Scaling 1 -> 2 workers on 1000 manoeuvres (target >= 1.8x); it also prints the serial
#    part (the calling thread's CPU per run against the run's) and the Python side per run
#    against the core's run (target <= 5 %).
"$PY" benches/batch_scaling.py --n 1000 --repeats 3
load
# 3. The Monte Carlo of 1000 manoeuvres on 2 workers against the reference simulator's own
#    loop run 1000 times, timed in the same process (target >= 300x; wall clock, and the same
#    in CPU time over the workers).
"$PY" benches/compare_autopilot.py --repeats 3 --batch 1000
load
