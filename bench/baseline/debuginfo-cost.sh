#!/usr/bin/env bash
# What debug info costs a cold build: `cargo build -p spacearm-sim --profile test` (the simulator
# and everything under it, as `cargo test` builds them) from an empty target directory, once with
# line tables only (the dev and test profiles' setting, Cargo.toml) and once with full debug info.
# Prints the CPU seconds (user + sys, which other load on the machine changes less than the wall
# time), the wall time and the target directory's size of each.
#
#   bench/baseline/debuginfo-cost.sh [SCRATCH_DIR]     (default: target/debuginfo-cost)
set -euo pipefail
cd "$(dirname "$0")/../.."
scratch=${1:-target/debuginfo-cost}
export CARGO_INCREMENTAL=0
for setting in line-tables-only full; do
    dir="$scratch/$setting"
    rm -rf "$dir"
    /usr/bin/time -f "$setting: %U s user + %S s sys, %e s wall" \
        env CARGO_PROFILE_DEV_DEBUG="$setting" CARGO_PROFILE_TEST_DEBUG="$setting" \
        cargo build -q -p spacearm-sim --profile test --target-dir "$dir"
    du -sh "$dir"
done
rm -rf "$scratch"
