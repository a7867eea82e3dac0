#!/usr/bin/env bash
# Every ```toml snippet in docs/ and every examples/**/*.toml passes `granum check` (exit 0; a
# *.calibration.toml: `granum calibrate --check`).
# A snippet is a complete case unless its first line is `# fragment: ...`; a fragment is appended
# to the harness below (a minimal valid case with the materials sand, glass and steel) and the
# whole is checked. Usage: check_docs_snippets.sh GRANUM_BINARY SOURCE_DIR WORK_DIR
set -u
granum=$1
src=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
harness='[simulation]
dt = 1e-6
[contact]
preset = "hertz_mindlin"
[[material]]
name = "sand"
density = 2650
youngs_modulus = 5e7
poisson_ratio = 0.25
restitution = 0.5
friction = 0.5
[[material]]
name = "glass"
density = 2500
youngs_modulus = 5e7
poisson_ratio = 0.25
restitution = 0.5
friction = 0.3
[[material]]
name = "steel"
rigid = true
restitution = 0.5
friction = 0.3
[[wall]]
name = "floor"
type = "plane"
material = "steel"
point = [0, 0, 0]
normal = [0, 0, 1]
[[particles]]
lattice = { origin = [0.002, 0.002, 0.0015], spacing = [0.003, 0.003, 0.003], counts = [2, 2, 2] }
radius = 0.001
material = "sand"
[[stage]]
name = "settle"
time = 0.001
'
fail=0
n=0
# extract the snippets: docs/PAGE.md -> WORK/PAGE_K.toml
/usr/bin/python3 - "$src/docs" "$work" << 'PY'
import os, re, sys
docs, work = sys.argv[1], sys.argv[2]
for root, _, files in os.walk(docs):
    for f in sorted(files):
        if not f.endswith(".md"):
            continue
        text = open(os.path.join(root, f), encoding="utf-8").read()
        for k, m in enumerate(re.finditer(r"^```toml\n(.*?)^```", text, re.S | re.M)):
            name = os.path.relpath(os.path.join(root, f), docs).replace("/", "_")[:-3]
            open(os.path.join(work, f"{name}_{k + 1}.toml"), "w", encoding="utf-8").write(m.group(1))
PY
for f in "$work"/*.toml; do
  [[ -e $f ]] || continue
  n=$((n + 1))
  if head -n 1 "$f" | grep -q '^# fragment:'; then
    { printf '%s\n' "$harness"; cat "$f"; } > "$f.case.toml"
    target=$f.case.toml
  else
    target=$f
  fi
  out=$(cd "$src/docs" && timeout 60 "$granum" check "$target" 2>&1) || { echo "FAIL docs snippet $(basename "$f"):"; echo "$out" | tail -n 5; fail=1; }
done
while IFS= read -r f; do
  n=$((n + 1))
  # a calibration file (docs/calibration.md) is validated by `granum calibrate --check`
  verb=(check)
  [[ $f == *.calibration.toml ]] && verb=(calibrate --check)
  # the case of a calibration with `prepare` loads what the prepare run writes: its calibration
  # file's `calibrate --check` validates it as far as it can without that run
  if [[ $f != *.calibration.toml ]] &&
    grep -lq "^case = \"$(basename "$f")\"" "$(dirname "$f")"/*.calibration.toml 2>/dev/null &&
    grep -q '^prepare = ' $(grep -l "^case = \"$(basename "$f")\"" "$(dirname "$f")"/*.calibration.toml); then
    continue
  fi
  out=$(timeout 120 "$granum" "${verb[@]}" "$f" 2>&1) || { echo "FAIL $f:"; echo "$out" | tail -n 5; fail=1; }
done < <(find "$src/examples" -name '*.toml' | sort)
echo "$n snippets and examples checked"
[[ $n -gt 0 ]] || exit 1
exit $fail
