#!/usr/bin/env bash
# A bonded crush with a time step above the bonded packing's critical step: the warning when the
# bonds are made, a blow-up whose explanation names the bonded time step, and crush.csv kept.
# Usage: crush_blowup_test.sh GRANUM CASES_DIR WORK_DIR
set -u
granum=$1
cases=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
fail() {
  echo "FAIL: $*"
  exit 1
}
out=$("$granum" run "$cases/crush_bonded_blowup.toml" --out "$work/run" -q 2>&1)
rc=$?
[[ $rc -eq 3 ]] || { echo "$out"; fail "exit status $rc, expected 3 (blow-up)"; }
[[ $out == *"of the bonded packing's critical step"*"above it bonded grains may blow up"* ]] ||
  { echo "$out"; fail "no warning about the bonded critical step"; }
[[ $out == *"bonded time step: dt = "*"of the packing's critical step"* ]] ||
  { echo "$out"; fail "the blow-up report does not name the bonded time step"; }
[[ -s $work/run/crush.csv ]] || fail "crush.csv was not written at the blow-up"
rows=$(($(wc -l < "$work/run/crush.csv") - 1))
((rows >= 2)) || fail "crush.csv holds $rows rows, expected the rows before the blow-up"
grep -q '"status": "blow_up"' "$work/run/run.json" || fail "run.json status"
echo "crush blow-up: ok ($rows rows kept)"
