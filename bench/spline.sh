#!/usr/bin/env bash
# The speed goal of issue #5: libspiro's 15-point test glyph (examples/glyph.toml) as a lath DES
# spline, smooth and with corners = [0, 1, 7, 8], timed as a whole `lath batch` process.
#
#   bench/spline.sh
#
# Builds `lath` (lath-cli) in release mode, writes bench/out/spline/{smooth,corners}.jsonl with
# K copies of the glyph each ("samples": 5, so that the solve dominates the output), then runs
# `lath batch FILE -o OUT.jsonl` RUNS times per file and takes the median wall time of the
# whole process divided by K: the microseconds per solve, whole process included. After the
# timed runs it checks every output line (crates/lath-io/examples/spline_check.rs): no error,
# converged, 15 pin_s, a sample at each pin_s exactly and within PIN_TOL (relative to the
# pins' extent, 385) of its pin; and, from a solve of the same problem in the checker (the
# result must be the same curve to 1e-12), every span's end within PIN_TOL of the next pin.
# It prints the largest misses, the iterations and the collocation points per span.
#
# Environment: K (default 2000) copies per file; RUNS (default 5); THREADS (default 1, the
# rayon pool of `lath batch`: 1 gives the time of one solve on one core, as libspiro's
# figure is; `THREADS=2` uses both cores); PIN_TOL (default 1e-10); BASELINE (optional: the
# path of another `lath` binary, e.g. one built from an older commit with `--target-dir`,
# run alternately with this one on the same files, so that both medians and their ratio come
# from one run under the same load). Output: bench/out/spline/summary.txt (also printed),
# with the machine (lscpu), load (uptime), commit and build flags (the repository's
# .cargo/config.toml builds for this machine's CPU; `RUSTFLAGS=""` gives the generic target).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
out="$here/out/spline"
k="${K:-2000}"
runs="${RUNS:-5}"
threads="${THREADS:-1}"
pin_tol="${PIN_TOL:-1e-10}"

(
    cd "$root"
    cargo build --release --quiet -p lath-cli
    cargo build --release --quiet -p lath-io --example spline_check
)
lath="$root/target/release/lath"
checker="$root/target/release/examples/spline_check"
mkdir -p "$out"

# --- the problems: one glyph per line, compact JSON
pins='[[334, 117], [305, 176], [212, 142], [159, 171], [224, 237], [347, 335], [202, 467], [81, 429], [114, 368], [201, 402], [276, 369], [218, 308], [91, 211], [124, 111], [229, 82]]'
smooth="{\"pins\": $pins, \"closed\": true, \"energy\": \"des\", \"samples\": 5}"
corners="{\"pins\": $pins, \"closed\": true, \"energy\": \"des\", \"corners\": [0, 1, 7, 8], \"samples\": 5}"
for name in smooth corners; do
    line="${!name}"
    for ((i = 0; i < k; i++)); do echo "$line"; done > "$out/$name.jsonl"
done

summary="$out/summary.txt"
{
    echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "git HEAD: $(git -C "$root" rev-parse --short HEAD 2>/dev/null || echo none)$(
        git -C "$root" diff --quiet HEAD -- crates 2>/dev/null || echo ' plus uncommitted changes')"
    echo "cpu: $(lscpu | sed -n 's/^Model name: *//p' | head -1), $(nproc) cores"
    echo "load before: $(uptime | sed 's/.*load average/load average/')"
    echo "lath --version: $("$lath" --version)"
    if [[ -v RUSTFLAGS ]]; then
        echo "rustflags: RUSTFLAGS=\"$RUSTFLAGS\""
    else
        echo "rustflags: $(sed -n 's/^rustflags *= *//p' "$root/.cargo/config.toml" 2>/dev/null) (.cargo/config.toml)"
    fi
    echo "K = $k copies per file, $runs runs each, RAYON_NUM_THREADS=$threads, samples 5"
} | tee "$summary"

now_ns() { date +%s%N; }

baseline="${BASELINE:-}"
median_us() { printf '%s\n' "$@" | sort -n | awk -v k="$k" '{a[NR] = $1} END {printf "%.1f", a[int((NR + 1) / 2)] / 1000 / k}'; }
all_us() { printf '%s\n' "$@" | awk -v k="$k" '{printf "%s%.1f", (NR > 1 ? " " : ""), $1 / 1000 / k}'; }
time_batch() {
    local bin="$1" file="$2" outfile="$3" t0 t1
    rm -f "$outfile"
    t0=$(now_ns)
    RAYON_NUM_THREADS="$threads" "$bin" batch "$file" -o "$outfile"
    t1=$(now_ns)
    echo $((t1 - t0))
}

for name in smooth corners; do
    times=()
    base_times=()
    for ((r = 0; r < runs; r++)); do
        if [ -n "$baseline" ]; then
            base_times+=($(time_batch "$baseline" "$out/$name.jsonl" "$out/$name.base.jsonl"))
        fi
        times+=($(time_batch "$lath" "$out/$name.jsonl" "$out/$name.out.jsonl"))
    done
    median=$(median_us "${times[@]}")
    check=$("$checker" "$out/$name.jsonl" "$out/$name.out.jsonl" "$pin_tol")
    printf '%-8s %8s us per solve (median of runs: %s us; whole process / K); %s\n' \
        "$name" "$median" "$(all_us "${times[@]}")" "$check" | tee -a "$summary"
    if [ -n "$baseline" ]; then
        bmed=$(median_us "${base_times[@]}")
        printf '%-8s %8s us per solve with BASELINE %s (median of runs: %s us, alternating with the runs above): %s times the time of this build\n' \
            "" "$bmed" "$baseline" "$(all_us "${base_times[@]}")" \
            "$(awk -v a="$bmed" -v b="$median" 'BEGIN {printf "%.2f", a / b}')" | tee -a "$summary"
    fi
done
echo "load after: $(uptime | sed 's/.*load average/load average/')" | tee -a "$summary"
