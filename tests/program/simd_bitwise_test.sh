#!/usr/bin/env bash
# The vectorised kernels (src/granum/sim/pair_kernel_simd.hpp, drift_kernel_simd.hpp) through the
# program: cases run with them and with GRANUM_SIMD=off (the scalar loops) must give byte-identical
# particles_final.csv and series.csv; run.json names the kernel that ran; and the binary holds no
# fused multiply-add instruction (a fused product rounds once, the scalar code twice).
# usage: simd_bitwise_test.sh GRANUM CASES_DIR WORK
set -euo pipefail
granum=$1 cases=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fail=0
run_pair() {  # name case [--set ...]
  local name=$1 case=$2
  shift 2
  GRANUM_SIMD=off "$granum" run "$case" -q --threads 1 -o "$work/$name-off" "$@" >"$work/$name-off.log" 2>&1
  "$granum" run "$case" -q --threads 2 -o "$work/$name-on" "$@" >"$work/$name-on.log" 2>&1
  for f in particles_final.csv series.csv; do
    if ! cmp -s "$work/$name-off/$f" "$work/$name-on/$f"; then
      echo "FAIL $name: $f differs between the scalar loops (1 thread) and the vector kernels (2 threads)"
      fail=1
    fi
  done
  local k_off k_on
  k_off=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['timings']['phases']['pair_kernel'])" "$work/$name-off/run.json")
  k_on=$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['timings']['phases']['pair_kernel'])" "$work/$name-on/run.json")
  if [[ $k_off != scalar ]]; then echo "FAIL $name: GRANUM_SIMD=off ran the $k_off kernel"; fail=1; fi
  if [[ $k_on == scalar || $k_on == off ]]; then echo "FAIL $name: the vector kernel did not run ($k_on)"; fail=1; fi
  echo "$name: scalar and $k_on kernels give the same bytes"
}
run_pair oedometer "$cases/oedometer_small.toml"
run_pair tiny_no_rolling "$cases/tiny.toml" --set contact.rolling=none
run_pair tiny_limit "$cases/tiny.toml" --set contact.limit_damping=true
if command -v objdump >/dev/null; then
  fused=$(objdump -d --no-show-raw-insn "$granum" | grep -cE '\svf(n)?m(add|sub)' || true)
  if [[ $fused != 0 ]]; then
    echo "FAIL: $fused fused multiply-add instructions in $granum"
    objdump -d --no-show-raw-insn "$granum" | awk '/^[0-9a-f]+ <.*>:$/{f=$2} /\svf(n)?m(add|sub)/{print f}' | sort | uniq -c | head
    fail=1
  else
    echo "no fused multiply-add instruction in the binary"
  fi
fi
exit $fail
