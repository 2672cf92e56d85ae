#!/usr/bin/env bash
# The CI fuzz gate: every cargo-fuzz target in fuzz/ replays its committed seeds, then runs a
# fixed number of generated inputs from a fixed libFuzzer seed, and fails if any input
# crashes, hangs (-timeout) or runs out of memory.
#
# The same inputs on every machine: what the gate tries depends on the seed, the committed
# seeds and the number of runs, never on the machine's speed (a run bounded by time tries more
# inputs on a faster machine, so one commit could pass on one run and fail on the next). Each
# target's number of runs (RUNS below) is about what it executes in 15 s on the 2-core
# development machine. FUZZ_SCALE multiplies them all (e.g. 0.1 for a quick look).
#
# Hash tables with random seeds would make the sequence differ from run to run (the order a
# table is walked in, and its probe lengths, change which code runs and how often, and so
# which inputs libFuzzer keeps); their seeds are fixed:
# - std's (spade's, through `RandomState`) come from getrandom(2), answered from a fixed
#   sequence by a preloaded shim (.ci/fixed-getrandom.c);
# - foldhash's (spade's and parry's hashbrown tables) mix in addresses: address-space
#   randomisation is off (setarch -R);
# - and libFuzzer counts which edges ran, not how often (-use_counters=0).
# libFuzzer's own clock is kept out too: -reload=0 (it re-reads its corpus folder every second
# by default, and a re-read of a reduced input counts as a run).
# Two runs of this script report the same coverage and corpus for every target.
#
# Not a fuzzing campaign: long, time-bounded campaigns are a separate command (fuzz/README.md)
# whose finds become regression tests and committed seeds.
#
# Needs a nightly toolchain (libFuzzer's sanitizer coverage flags are nightly-only) and
# cargo-fuzz; installs what is missing. Installing cargo-fuzz from source takes about a minute
# on two cores, building the targets three to four minutes more.
set -euo pipefail
cd "$(dirname "$0")/.."

seed="${FUZZ_SEED:-1}"
scale="${FUZZ_SCALE:-1}"
# Inputs per target after the committed seeds.
declare -A RUNS=(
    [scene]=125000
    [gltf]=360000
    [fracture]=22000
    [loader]=450000
    [cli]=30000
)
read -r -a targets <<<"${FUZZ_TARGETS:-scene gltf fracture loader cli}"

if ! rustup run nightly rustc --version >/dev/null 2>&1; then
    rustup toolchain install nightly --profile minimal
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    # --locked: the versions cargo-fuzz was released with (its own lock file).
    cargo install cargo-fuzz --locked
fi

cd fuzz
# Build all targets once; they are then run directly (cargo fuzz run would also rebuild).
cargo +nightly fuzz build
triple="$(rustc +nightly -vV | sed -n 's/^host: //p')"
# Everything a run sees is fixed: its binary, seeds, corpus and artifacts under one fixed
# folder, started there with a fixed environment (argument and environment sizes move the
# stack, whose addresses foldhash mixes into its seeds), the getrandom shim preloaded and
# address-space randomisation off.
gate=/tmp/blast-fracture-fuzz-gate
rm -rf "$gate"
mkdir -p "$gate/bin"
cc -O2 -shared -fPIC -o "$gate/fixed-getrandom.so" ../.ci/fixed-getrandom.c
run_env=(env -i PATH=/usr/bin:/bin HOME="$gate" LD_PRELOAD="$gate/fixed-getrandom.so")
norandom=(setarch "$(uname -m)" -R)
if ! "${norandom[@]}" true 2>/dev/null; then
    echo "fuzz: setarch -R is refused here; hash seeds may vary between runs" >&2
    norandom=()
fi
for t in "${targets[@]}"; do
    # Ten digits whatever the number (the arguments' length moves the stack too).
    runs=$(awk -v n="${RUNS[$t]}" -v s="$scale" 'BEGIN { r = int(n * s); printf "%010d", (r < 1 ? 1 : r) }')
    cp "target/$triple/release/$t" "$gate/bin/$t"
    # A fresh corpus; seeds/<t> holds the committed inputs, every earlier find among them,
    # which libFuzzer runs first.
    mkdir -p "$gate/corpus/$t" "$gate/seeds/$t" "$gate/artifacts/$t"
    if [ -d "seeds/$t" ]; then cp seeds/"$t"/* "$gate/seeds/$t/"; fi
    quiet=()
    if [ "$t" = cli ]; then quiet=(-close_fd_mask=3); fi
    echo "fuzz: $t, the committed seeds then $runs inputs (seed $seed)"
    # Absolute corpus paths: the cli target changes into a sandbox directory.
    # -close_fd_mask=3 for cli only: it prints help texts and error lines on every run
    # (libFuzzer's own report still comes; replay a crash to see its panic message).
    # -timeout: an input slower than 10 s is a hang.
    # -max_len: glTF and scene inputs larger than libFuzzer's 4 KiB default.
    # The log goes to a file (libFuzzer prints a line per new coverage feature); on failure its
    # tail shows the panic and where the crashing input was written.
    log="$gate/$t.log"
    start=$SECONDS
    if ! (cd "$gate" && "${run_env[@]}" ${norandom[@]+"${norandom[@]}"} "bin/$t" \
        -artifact_prefix="$gate/artifacts/$t/" -seed="$seed" -runs="$runs" -reload=0 \
        -use_counters=0 -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        ${quiet[@]+"${quiet[@]}"} -print_final_stats=1 "$gate/corpus/$t" "$gate/seeds/$t" \
        >"$log" 2>&1); then
        # The panic message (libFuzzer's report comes after a long dump of the input).
        grep -E -A 4 "panicked at|ERROR: libFuzzer|SUMMARY" "$log" | head -n 40 >&2 || true
        tail -n 30 "$log" >&2
        mkdir -p "artifacts/$t"
        cp "$gate/artifacts/$t"/* "artifacts/$t/" 2>/dev/null || true
        echo "fuzz: $t FAILED; the input is in fuzz/artifacts/$t/ (replay: cargo +nightly fuzz run $t <file>)" >&2
        exit 1
    fi
    # The seeds replayed (libFuzzer's INITED line), where it ended and the total executed.
    grep -E '^#[0-9]+[[:space:]]+INITED' "$log" | head -n 1 || true
    grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1 || true
    grep -E '^stat::(number_of_executed_units|average_exec_per_sec)' "$log" || true
    echo "fuzz: $t took $((SECONDS - start)) s"
done
rm -rf "$gate"
echo "fuzz: all ${#targets[@]} targets ran their fixed inputs without a crash"
