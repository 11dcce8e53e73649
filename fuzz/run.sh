#!/usr/bin/env bash
# Runs every fuzz target for a bounded time from the committed seeds.
# Usage: fuzz/run.sh [SECONDS_PER_TARGET] [TARGET...]   (default 60 s, all targets)
# New inputs found go to fuzz/target/work-corpus/<target>/ (not committed); a crash, hang
# or allocation bomb is saved in fuzz/artifacts/<target>/ and fails the script.
set -euo pipefail
cd "$(dirname "$0")"
secs="${1:-60}"
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(ply_ascii ply_binary xyz pcd obj synth_spec conf template)
fi
# cargo-fuzz needs nightly flags (-Z sanitizer); the pinned stable toolchain accepts them
# with RUSTC_BOOTSTRAP=1.
export RUSTC_BOOTSTRAP=1
cargo fuzz build
status=0
for t in "${targets[@]}"; do
  work="target/work-corpus/$t"
  log="target/fuzz-$t.log"
  mkdir -p "$work"
  echo "== fuzz $t for ${secs}s"
  # -timeout: one input taking over 5 s is a hang; -rss_limit_mb: 1 GiB is an allocation
  # bomb for inputs of at most 64 KiB.
  if cargo fuzz run "$t" "$work" "corpus/$t" -- \
    -max_total_time="$secs" -timeout=5 -rss_limit_mb=1024 -max_len=65536 \
    -print_final_stats=1 >"$log" 2>&1; then
    grep -E '^(Done|stat::peak_rss_mb)' "$log" || true
  else
    echo "fuzz $t FAILED; the input is in fuzz/artifacts/$t/; log: fuzz/$log" >&2
    grep -E -A30 '^(==[0-9]+==|thread .* panicked)' "$log" | head -60 >&2 || tail -40 "$log" >&2
    status=1
  fi
done
exit "$status"
