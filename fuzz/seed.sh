#!/usr/bin/env bash
# Seeds the corpus of the read_solve fuzz target (issue #18 §4): every problem in examples/
# (the TOML files whole, the JSON lines of examples/*.jsonl one a file, and each .jsonl whole
# as a batch), and the fixtures of crates/lath-cli/tests/fixtures/. Run from anywhere; the
# corpus (fuzz/corpus/read_solve) is not committed.
#
#   fuzz/seed.sh && cargo +nightly fuzz run read_solve fuzz/corpus/read_solve -- \
#       -dict=fuzz/read_solve.dict -max_total_time=3600 -timeout=10 -rss_limit_mb=2048
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="$root/fuzz/corpus/read_solve"
mkdir -p "$out"
for f in "$root"/examples/*.toml "$root"/crates/lath-cli/tests/fixtures/*.{toml,json}; do
    cp "$f" "$out/$(basename "$f")"
done
for f in "$root"/examples/*.jsonl; do
    cp "$f" "$out/$(basename "$f")"
    n=0
    while IFS= read -r line; do
        n=$((n + 1))
        [ -n "${line// /}" ] || continue
        printf '%s' "$line" > "$out/$(basename "$f" .jsonl)-$n.json"
    done < "$f"
done
echo "$(ls "$out" | wc -l) files in $out"
