#!/usr/bin/env bash
# The firmware-shaped core: builds northfinder-ffi (its own workspace: fmt, clippy, tests), the
# no_std static library in release, checks that the committed header is the generated one and
# that the library needs no heap, then compiles the C tests with `cc -std=c99 -Wall -Wextra
# -Werror`, links them against the library and runs them on the shared vectors (../../vectors).
# Exits non-zero on any failure. Run from anywhere: `bash crates/northfinder-ffi/run-c-test.sh`.
set -euo pipefail
cd "$(dirname "$0")"
vectors=../../vectors
lib=target/release/libnorthfinder_ffi.a
out=target/c
# A stale or missing include/northfinder.h fails the build (build.rs) instead of being rewritten.
export NORTHFINDER_FFI_CHECK_HEADER=1

echo "-- cargo fmt --check (northfinder-ffi's own workspace)"
cargo fmt --check
echo "-- cargo clippy --all-targets -D warnings"
cargo clippy --all-targets --locked -- -D warnings
echo "-- cargo test"
cargo test --locked
echo "-- cargo build --release: $lib (no_std, panic = abort); the committed header matches"
cargo build --release --locked
ls -l "$lib" include/northfinder.h

echo "-- the library needs no heap: what it takes from outside, all of its members linked"
# binutils' nm hands objects that carry LLVM bitcode (compiler_builtins' do) to the LLVM gold
# plugin, which fails on newer bitcode and then lists none of their symbols: name the ELF target
# to skip the plugin, and treat anything nm prints on stderr as a failure.
nm_() {
    if [ "$(uname -m)" = x86_64 ]; then nm --target=elf64-x86-64 "$@"; else nm "$@"; fi
}
mkdir -p "$out"
ld -r --whole-archive -o "$out/whole.o" "$lib"
nm_ -u "$out/whole.o" 2>"$out/nm.err" | awk '{print $NF}' | sort -u >"$out/needs.txt"
nm_ -A "$lib" 2>>"$out/nm.err" >"$out/symbols.txt"
if [ -s "$out/nm.err" ]; then
    echo "nm could not read the library:" >&2
    cat "$out/nm.err" >&2
    exit 1
fi
echo "needs: $(tr '\n' ' ' <"$out/needs.txt")"
heap='^(malloc|calloc|realloc|free|aligned_alloc|posix_memalign|memalign|__rust_alloc|__rust_dealloc|__rust_realloc|__rust_alloc_zeroed|__rust_alloc_error_handler|__rg_alloc|__rdl_alloc)$'
if grep -E "$heap" "$out/needs.txt"; then
    echo "the library needs an allocator" >&2
    exit 1
fi
if awk '{print $2}' "$out/symbols.txt" | grep -E "$heap"; then
    echo "the library names an allocator symbol" >&2
    exit 1
fi
# Anything beyond these (memory primitives and the panic path's abort) is a new dependency of
# the firmware: look at it before allowing it here.
unexpected=$(grep -vE '^(abort|memcpy|memmove|memset|memcmp|bcmp)$' "$out/needs.txt" || true)
if [ -n "$unexpected" ]; then
    echo "the library needs more than abort and the mem* functions: $unexpected" >&2
    exit 1
fi
echo "ok: no malloc, free or __rust_alloc; nothing but abort and mem* from outside"

echo "-- the C tests: cc -std=c99 -Wall -Wextra -Werror"
CC=${CC:-cc}
for t in api_test vector_test; do
    "$CC" -std=c99 -Wall -Wextra -Werror -Iinclude "tests/c/$t.c" "$lib" -lm -o "$out/$t"
done
if command -v c++ >/dev/null; then
    c++ -std=c++11 -Wall -Wextra -Werror -fsyntax-only -x c++ include/northfinder.h
    echo "the header also compiles as C++11"
fi

echo "-- api_test"
"$out/api_test"

# The answers, from $vectors/vectors.json (each number is checked to be there): the noise-free
# records against their truth to 0.001″ (the independent implementation agrees with it to better
# than that), the noisy one against `expected.paper` / `expected.sine` to 0.01′ in azimuth. On
# that record the encoder is exact and the rate constant, so the optimal method is the sine's.
passed=0
failed=0
in_json() {
    for v in "$@"; do
        if ! grep -qF -- "$v" "$vectors/vectors.json"; then
            echo "$v is not in $vectors/vectors.json: update this script" >&2
            exit 1
        fi
    done
}
run() { # record latitude height method azimuth pitch roll drift bias revolutions [tolerances]
    local record=$1 lat=$2 h=$3 method=$4 az=$5 pitch=$6 roll=$7 drift=$8 bias=$9 revs=${10}
    shift 10
    in_json "\"$record\"" "\"latitude_deg\": $lat" "\"height_m\": $h" "$az" "$pitch" "$roll" \
        "$drift" "$bias"
    echo "-- vector_test $record $method"
    if "$out/vector_test" --record "$vectors/$record" --latitude-deg "$lat" --height-m "$h" \
        --method "$method" --azimuth-deg "$az" --pitch-deg "$pitch" --roll-deg "$roll" \
        --drift-deg-h "$drift" --bias-ug "$bias" --revolutions "$revs" "$@"; then
        passed=$((passed + 1))
    else
        failed=$((failed + 1))
    fi
}
noisy=(--tol-azimuth-arcsec 0.6 --tol-tilt-arcsec 0.01 --tol-drift-deg-h 1e-5 --tol-bias-ug 0.01)
for method in paper sine optimal; do
    run paper-noiseless.csv 30.0 50.0 "$method" 60.0 1.5 -2.0 0.01 100.0 1
done
for method in paper sine optimal; do
    run south-reversed-3rev.csv -42.5 0.0 "$method" 300.0 -4.0 3.0 0.01 100.0 3
done
run paper-noisy-seed42.csv 30.0 50.0 paper 60.00782019454427 1.4999497980605094 \
    -1.9999920625763246 0.01182381727655267 100.40234300623945 1 "${noisy[@]}"
for method in sine optimal; do
    run paper-noisy-seed42.csv 30.0 50.0 "$method" 60.00420181494691 1.499948661681836 \
        -1.9999898834495646 0.011843029141829043 100.4012788538957 1 "${noisy[@]}"
done
echo "vectors: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
