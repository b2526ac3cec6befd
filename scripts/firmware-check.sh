#!/usr/bin/env bash
# The flight controllers on an emulated Cortex-M7, bit for bit against the host
# (docs/microcontroller.md):
#   1. installs what it needs: the thumbv7em-none-eabihf target and llvm-tools (rustup), and
#      qemu-system-arm (Debian) when absent; fails if any of them cannot be had;
#   2. builds the firmware images (one per traced controller) for the Cortex-M7's
#      double-precision FPU and lints them for the target;
#   3. proves from the images that f64 runs on the FPU (vadd.f64, vmul.f64, vdiv.f64 present, no
#      call to a software double routine) and that no heap allocator is linked;
#   4. records the traces on the host (`flight-trace record`): Case 3's NFTSMC and NFTSMC-WNN,
#      Case 1's HOSMC, Case 4's NFTSMC-RBF and NFTSMC-DO for 3 s (30 000 samples each), and
#      spatial-case3's NFTSMC-WNN on the 7-joint arm for 3 s (3 000 samples);
#   5. replays each trace under qemu-system-arm (mps2-an500, -icount shift=0) and compares the
#      torques with the host's bit for bit (`flight-trace check`), printing the figures.
# Output goes to target/flight-trace. FIRMWARE_SECONDS and FIRMWARE_SPATIAL_SECONDS change the
# trace lengths.
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_INCREMENTAL=0
target=thumbv7em-none-eabihf
out=target/flight-trace
images=target/$target/firmware
start=$(date +%s)
step() { printf '\n==> %s (t+%ss)\n' "$1" "$(($(date +%s) - start))"; }

step "toolchain: the $target target and llvm-tools"
if ! rustup target add "$target"; then
    echo "error: the $target target cannot be installed; the firmware check cannot run" >&2
    exit 1
fi
if ! rustup component add llvm-tools; then
    echo "error: llvm-tools cannot be installed; the firmware check cannot run" >&2
    exit 1
fi
llvm_bin="$(rustc --print sysroot)/lib/rustlib/$(rustc -vV | sed -n 's/^host: //p')/bin"

step "qemu-system-arm"
if ! command -v qemu-system-arm >/dev/null 2>&1; then
    if ! { apt-get update -qq && DEBIAN_FRONTEND=noninteractive \
        apt-get install -y -qq --no-install-recommends qemu-system-arm >/dev/null; }; then
        echo "error: qemu-system-arm cannot be installed; the firmware check cannot run" >&2
        exit 1
    fi
fi
qemu-system-arm --version | head -n 1
if ! qemu-system-arm -machine help | grep -q '^mps2-an500 '; then
    echo "error: this qemu-system-arm has no mps2-an500 (Cortex-M7) machine" >&2
    exit 1
fi

step "firmware images for $target (target-cpu=cortex-m7: .cargo/config.toml)"
cargo build -q -p spacearm-firmware --features target --target "$target" --profile firmware
cargo clippy -q -p spacearm-firmware --features target --target "$target" --profile firmware \
    -- -D warnings
names=$(sed -n 's/^name = "\(.*\)"$/\1/p' crates/firmware/Cargo.toml | grep -v '^spacearm-firmware$')
mkdir -p "$out"

step "f64 on the FPU and no allocator, from the images"
for name in $names; do
    elf=$images/$name
    # --mcpu: the ELF file does not tell the disassembler that the FPU has double precision.
    "$llvm_bin/llvm-objdump" -d -C --mcpu=cortex-m7 --no-show-raw-insn "$elf" >"$out/$name.dis"
    for insn in vadd.f64 vmul.f64 vdiv.f64; do
        if ! grep -q "$insn" "$out/$name.dis"; then
            echo "error: $name has no $insn: f64 does not run on the FPU" >&2
            exit 1
        fi
    done
    # No call to a run-time ABI software double routine (__aeabi_dadd, __aeabi_dmul, ...), except
    # from core's own f64 formatting: core is prebuilt for the target's single-precision default,
    # and the controllers reach it only through the message of a panic that cannot happen (f64's
    # clamp with bounds out of order).
    soft=$(awk '/^[0-9a-f]+ </ { fn = $0 } /\tbl\t.*<__aeabi_d|\tb\.w\t.*<__aeabi_d/ { print fn }' \
        "$out/$name.dis" | sort -u | grep -v -E '<<f64 as core::fmt::(Debug|Display)>::fmt>:|core::fmt::float::' || true)
    if [ -n "$soft" ]; then
        echo "error: $name calls software double-precision routines from:" >&2
        echo "$soft" >&2
        exit 1
    fi
    # Rust's allocator shims: any heap allocation would link them.
    if "$llvm_bin/llvm-nm" "$elf" | grep -E '__rust_alloc|__rg_alloc|__rdl_alloc|__rust_realloc|__rust_dealloc'; then
        echo "error: $name links a heap allocator" >&2
        exit 1
    fi
    "$llvm_bin/llvm-size" "$elf" >"$out/$name.size"
    printf '%-26s %5s vadd.f64 %5s vmul.f64 %4s vdiv.f64 in the image; no software f64 call, no allocator\n' "$name" \
        "$(grep -c vadd.f64 "$out/$name.dis")" "$(grep -c vmul.f64 "$out/$name.dis")" \
        "$(grep -c vdiv.f64 "$out/$name.dis")"
done

step "traces recorded on the host"
# The host tool as `cargo test --workspace` builds it for its tests (target/debug/flight-trace):
# after scripts/test.sh, as in CI, nothing is rebuilt (a separate `cargo build` of it would
# rebuild the workspace's crates with other features).
cargo test -q --workspace --no-run
target/debug/flight-trace record --out "$out" \
    --seconds "${FIRMWARE_SECONDS:-3}" --spatial-seconds "${FIRMWARE_SPATIAL_SECONDS:-3}"

step "replays under qemu-system-arm (mps2-an500, Cortex-M7, -icount shift=0)"
for name in $names; do
    rm -f "$out/$name.target.tau"
    t0=$(date +%s)
    if ! timeout 600 qemu-system-arm -machine mps2-an500 -cpu cortex-m7 -nographic -monitor none \
        -serial none -icount shift=0 \
        -semihosting-config "enable=on,target=native,arg=$name,arg=$out/$name.trace,arg=$out/$name.target.tau" \
        -kernel "$images/$name" >"$out/$name.qemu.txt" 2>&1; then
        cat "$out/$name.qemu.txt" >&2
        echo "error: the firmware $name failed under QEMU" >&2
        exit 1
    fi
    echo "$name: $(($(date +%s) - t0)) s"
done

step "torques: firmware against host, bit for bit; figures"
target/debug/flight-trace check "$out"
step "done"
