#!/usr/bin/env bash
# lath against scipy's solve_bvp on the same seeded random plane DES problems.
#
#   bench/compare.sh [--quick] [extra arguments for compare.py]
#   bench/compare.sh --space [--quick] [extra arguments for compare3d.py]
#
# Creates (once) a virtual environment in bench/.venv with numpy and scipy from PyPI, builds
# `lath` (lath-cli) and the bench_batch example in release mode, then runs bench/compare.py on
# two problem families: `arc` (moderate data near the circular arc through the end points; the
# headline figures) and `buckled` (end angles independent of the arc: loops and S-shapes under
# compression beyond the first buckling loads). Results go to bench/out/<family>/ (report.md,
# summary.json, problems.jsonl, lath_batch.jsonl). See bench/RESULTS.md for the last run.
#
# --space: the 3D comparison instead (bench/compare3d.py: lath::space::fem in-process through the
# bench_space example and `lath batch`, against solve_bvp on the natural-frame equilibrium
# ODE); results in bench/out/space/. N3 (default 40) random problems plus R5 and R6.
#
# --quick: 100 arc and 50 buckled problems, fewer repeats (a smoke test, a few minutes); with
# --space, 6 random problems plus R5 and R6.
# Environment: PYTHON (default python3) creates the venv; N (default 1000) problems in the
# arc family, NB (default 300) in the buckled family; BASELINE (optional: the path of another
# `lath` binary, e.g. one built from an older commit with `--target-dir`): its `lath batch`
# runs alternately with this build's on the same problem files (before each run of this one),
# so that both medians and their ratio come from one run under the same load (in report.md and
# summary.json, with whether the two outputs are the same bytes).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
venv="$here/.venv"
out="$here/out"
n="${N:-1000}"
nb="${NB:-300}"
extra=()
quick=0
space=0
for arg in "$@"; do
    if [[ "$arg" == "--quick" ]]; then
        quick=1
    elif [[ "$arg" == "--space" ]]; then
        space=1
    else
        extra+=("$arg")
    fi
done
n3="${N3:-40}"
if (( quick && space )); then
    n3=6
    extra=(--batch-repeat 1 --inproc-repeat 2 "${extra[@]+"${extra[@]}"}")
elif (( quick )); then
    n=100
    nb=50
    extra=(--batch-repeat 2 --inproc-repeat 2 "${extra[@]+"${extra[@]}"}")
fi

# --- virtual environment (idempotent: reused when it imports numpy and scipy)
if ! "$venv/bin/python" -c 'import numpy, scipy' >/dev/null 2>&1; then
    if [[ -e "$venv" ]] && ! "$venv/bin/python" -c '' >/dev/null 2>&1; then
        echo "compare.sh: $venv is broken; recreating it" >&2
        rm -rf "$venv"
    fi
    if [[ ! -x "$venv/bin/python" ]]; then
        "${PYTHON:-python3}" -m venv "$venv"
    fi
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check numpy scipy
fi

# --- build (release) the command-line tool and the in-process timer
(
    cd "$root"
    cargo build --release --quiet -p lath-cli
    cargo build --release --quiet -p lath --example bench_batch --example bench_space
)
lath="$root/target/release/lath"
example="$root/target/release/examples/bench_batch"
example_space="$root/target/release/examples/bench_space"

# --- record what was measured
mkdir -p "$out"
{
    echo "date: $(date -u +%Y-%m-%dT%H:%M:%SZ)"
    echo "nproc: $(nproc)"
    echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
    echo "kernel: $(uname -sr)"
    echo "rustc: $(rustc --version)"
    echo "git HEAD: $(git -C "$root" rev-parse HEAD 2>/dev/null || echo none)"
    # The sources are edited in the working tree: fingerprint what was built.
    echo "sources sha256 (crates/*/src, Cargo.lock): $(cd "$root" && \
        find crates/lath/src crates/lath-io/src crates/lath-cli/src Cargo.lock -type f \
        -print0 | sort -z | xargs -0 sha256sum | sha256sum | cut -c1-16)"
    echo "lath --version: $("$lath" --version)"
    if [[ -n "${BASELINE:-}" ]]; then
        echo "BASELINE: $BASELINE ($("$BASELINE" --version))"
    fi
} | tee "$out/machine.txt"
baseline=()
if [[ -n "${BASELINE:-}" ]]; then
    baseline=(--baseline "$BASELINE")
fi

# --- run
if (( space )); then
    echo
    echo "=== space (-n $n3) ==="
    "$venv/bin/python" "$here/compare3d.py" --lath "$lath" --example "$example_space" \
        --out "$out/space" -n "$n3" "${baseline[@]+"${baseline[@]}"}" "${extra[@]+"${extra[@]}"}"
    exit 0
fi
for family in arc buckled; do
    echo
    if [[ "$family" == buckled ]]; then
        # solve_bvp at tol 1e-10 runs out of 50000 nodes (seconds per problem) on most of these.
        args=(--family buckled -n "$nb" --scipy-tol 1e-6 1e-8 --scipy-max-nodes 20000)
    else
        args=(--family arc -n "$n")
    fi
    echo "=== family $family (${args[*]}) ==="
    "$venv/bin/python" "$here/compare.py" --lath "$lath" --example "$example" \
        --out "$out/$family" "${args[@]}" "${baseline[@]+"${baseline[@]}"}" \
        "${extra[@]+"${extra[@]}"}"
done
