#!/usr/bin/env bash
# Runs every cargo-fuzz target in fuzz/ for a short while (FUZZ_SECONDS, default 30) and fails
# if any of them crashes, hangs (-timeout) or runs out of memory. A smoke test of the fuzz
# targets, not a fuzzing campaign: see fuzz/README.md for long runs.
#
# Needs a nightly toolchain (libFuzzer's sanitizer coverage flags are nightly-only) and
# cargo-fuzz; installs what is missing. Installing cargo-fuzz from source takes about a minute
# on two cores, building the targets three to four minutes more; each target then runs for
# FUZZ_SECONDS, so the whole script takes about 5 × FUZZ_SECONDS + 5 minutes from scratch.
#
# The inputs come from a fixed seed (FUZZ_SEED, default 1) and the committed seeds only (the
# corpus starts empty, in a temporary folder), so a run replays the start of the same sequence
# every time: a machine that runs longer covers what a shorter run tried. New inputs come from long local
# campaigns (fuzz/README.md), whose finds become regression tests.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${FUZZ_SECONDS:-30}"
seed="${FUZZ_SEED:-1}"
targets=(scene gltf fracture loader cli)

if ! rustup run nightly rustc --version >/dev/null 2>&1; then
    rustup toolchain install nightly --profile minimal
fi
if ! cargo fuzz --version >/dev/null 2>&1; then
    # --locked: the versions cargo-fuzz was released with (its own lock file).
    cargo install cargo-fuzz --locked
fi

cd fuzz
# Build all targets once (cargo fuzz run would build each anyway, one by one).
cargo +nightly fuzz build
for t in "${targets[@]}"; do
    # A fresh corpus; seeds/<t> holds the committed starting inputs.
    corpus="$(mktemp -d)"
    seeds=()
    if [ -d "seeds/$t" ]; then seeds=("$PWD/seeds/$t"); fi
    quiet=()
    if [ "$t" = cli ]; then quiet=(-close_fd_mask=3); fi
    echo "fuzz: $t for ${seconds} s"
    # Absolute corpus paths: the cli target changes into a sandbox directory.
    # -close_fd_mask=3 for cli only: it prints help texts and error lines on every run
    # (libFuzzer's own report still comes; replay a crash to see its panic message).
    # -timeout: an input slower than 10 s is a hang.
    # -max_len: glTF and scene inputs larger than libFuzzer's 4 KiB default.
    # The log goes to a file (libFuzzer prints a line per new coverage feature); on failure its
    # tail shows the panic and where the crashing input was written.
    log="$(mktemp)"
    if ! cargo +nightly fuzz run "$t" "$corpus" ${seeds[@]+"${seeds[@]}"} -- \
        -seed="$seed" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        ${quiet[@]+"${quiet[@]}"} -print_final_stats=1 >"$log" 2>&1; then
        # The panic message (libFuzzer's report comes after a long dump of the input).
        grep -E -A 4 "panicked at|ERROR: libFuzzer|SUMMARY" "$log" | head -n 40 >&2 || true
        tail -n 30 "$log" >&2
        echo "fuzz: $t FAILED; the input is in fuzz/artifacts/$t/ (replay: cargo +nightly fuzz run $t <file>)" >&2
        exit 1
    fi
    grep -E '^stat::(number_of_executed_units|average_exec_per_sec)' "$log" || true
    rm -rf "$log" "$corpus"
done
echo "fuzz: all ${#targets[@]} targets ran ${seconds} s each without a crash"
