#!/usr/bin/env bash
# Granule files through `granum run` and `granum check` (issue 9; docs/case-file.md, [[particles]]
# file; docs/cli.md, granum check), on a tiny granule of 300 primaries that the first case builds:
#  - build_crush.toml builds, saves (tiny.csv), bonds and crushes it to breakage; `granum check`'s
#    estimate of the crush (steps expected to s = 0.08 d + stop_margin, times the cost per
#    grain-step of a bonded calibration block) is within a factor 3 of the measured steps and of
#    the measured wall time of the stepping; load_crush.toml, the same crush of the saved file,
#    likewise (its cost from bonded trial steps of the loaded granule);
#  - load.toml loads tiny.csv without overlap_tolerance (the granule file's default, 1.5 x its
#    recorded max_overlap) and bonds the number of pairs within gap_tolerance, counted here by
#    brute force from the file, and the number build_crush.toml bonded; a tolerance below the
#    recorded max_overlap is refused (the default is what lets it in); a time step too long for
#    the loaded primaries' bonds is warned of;
#  - bad granule files (missing, cut inside a row, cut at a row boundary, cut inside the header,
#    another version, a LIGGGHTS dump, binary bytes) and plates that start inside the granule
#    (a file granule at step 0; a wall through a granule the case builds, refused before the
#    build): exit status 2 from both run and check, naming the file, line or key and the value.
# Usage: granule_input_test.sh GRANUM_BINARY CASES_DIR WORK_DIR
set -u
granum=$1
cases=$2/granule_input
work=$3
rm -rf "$work"
mkdir -p "$work"
cp "$cases"/*.toml "$work"/
cd "$work" || exit 1
fail() { echo "FAIL: $*"; exit 1; }
py=/usr/bin/python3

# --- the tiny granule: built, saved, bonded, crushed; then check's estimate against the run
# one thread for the timed runs and their estimates: on a machine shared with other jobs two
# threads' barriers make the wall time vary several-fold between two calls (measured: 200 to
# 14,000 steps/s for one 1,728-grain block within a minute), one thread much less
export OMP_NUM_THREADS=1
"$granum" run build_crush.toml --out run_build -q > build.log 2>&1
rc=$?
[[ $rc -eq 0 ]] || { cat build.log; fail "build_crush: exit status $rc, expected 0"; }
[[ -f tiny.csv ]] || fail "build_crush did not save tiny.csv"
head -n 1 tiny.csv | grep -qx "# granum granule 1" || fail "tiny.csv is not a granule file"
grep -q "^# max_overlap = " tiny.csv || fail "tiny.csv records no max_overlap"
"$granum" check build_crush.toml > check_build.txt 2>&1 || { cat check_build.txt; fail "check build_crush"; }
"$granum" run load_crush.toml --out run_load_crush -q > load_crush.log 2>&1
rc=$?
[[ $rc -eq 0 ]] || { cat load_crush.log; fail "load_crush: exit status $rc, expected 0"; }
"$granum" check load_crush.toml > check_load_crush.txt 2>&1 || { cat check_load_crush.txt; fail "check load_crush"; }
export OMP_NUM_THREADS=2
$py - << 'PY' || fail "estimates"
import json, re
def estimate(path):
    t = open(path).read()
    m = re.search(r"estimated steps: about (\d+) \(at most (\d+)\)", t)
    assert m, t
    c = re.search(r"estimated time: .* for (\d+) grains at ([0-9.eE+-]+) s per grain-step", t)
    assert c, t
    steps, bound, grains, cost = int(m[1]), int(m[2]), int(c[1]), float(c[2])
    assert bound > steps, (steps, bound)
    return steps, steps * grains * cost, t
def measured(run):
    j = json.load(open(run + "/run.json"))
    assert j["crush"]["broken"], j["crush"]
    steps = j["summary"]["steps"]
    wall = j["timings"]["wall_seconds"]  # the stepping: the granule build is not counted in it
    return steps, wall, j
for case, run in (("check_build.txt", "run_build"), ("check_load_crush.txt", "run_load_crush")):
    e_steps, e_time, text = estimate(case)
    m_steps, m_time, j = measured(run)
    print(f"{case}: estimated {e_steps} steps, {e_time:.3g} s; measured {m_steps} steps, {m_time:.3g} s "
          f"(s_B = {j['crush']['s_b']:.4g} m)")
    assert 1 / 3 < e_steps / m_steps < 3, (case, e_steps, m_steps)
    assert 1 / 3 < e_time / m_time < 3, (case, e_time, m_time)
t = open("check_build.txt").read()
assert "calibration block of 512 grains, bonded" in t, t
assert re.search(r"granule build: .* at most \d+:\d\d \(max_steps = 2000000 builder steps on 300 primaries", t), t
assert "measured on the first grains, bonded" in open("check_load_crush.txt").read()
PY

# --- the saved granule reloads with the file's default tolerance and bonds the same pairs
"$granum" run load.toml --out run_load -q > load.log 2>&1 || { cat load.log; fail "load: tiny.csv refused"; }
$py - << 'PY' || fail "bond count"
import csv, itertools, json, math
rows = [r for r in open("tiny.csv") if not r.startswith("#")]
g = list(csv.DictReader(rows))
p = [(float(r["x"]), float(r["y"]), float(r["z"]), float(r["radius"])) for r in g]
tol = 2.4e-6  # [bonds] gap_tolerance [m]
brute = sum(1 for a, b in itertools.combinations(p, 2)
            if math.dist(a[:3], b[:3]) - a[3] - b[3] <= tol)
def bonds(run):
    r = next(csv.DictReader(open(run + "/series.csv")))
    return int(r["bonds_intact [-]"])
print(f"bonds: brute force {brute}, reloaded {bonds('run_load')}")
assert brute > 300, brute
assert bonds("run_load") == brute, (bonds("run_load"), brute)
# the case that built the granule bonded the same pairs at the start of its approach
crush = json.load(open("run_build/run.json"))
events = open("run_build/events.csv").read()
assert f"{brute} bonds" in events, events
PY
max_ov=$(sed -n 's/^# max_overlap = //p' tiny.csv)
small=$($py -c "print(0.5 * $max_ov)")
out=$("$granum" check load.toml --set "particles[1].overlap_tolerance=$small" 2>&1)
rc=$?
[[ $rc -eq 2 && $out == *"tiny.csv"*"overlap"* ]] || { echo "$out" | head; fail "a tolerance below max_overlap was accepted (rc $rc)"; }

# the bonds' time scale of the loaded primaries is checked as for generated ones: dt = 0.3 dt_R is
# 0.3 x 9.37e-7 s / sqrt(m / (kb_n A)) = 5.64e-7 s = 0.50 of it (r = 0.122 mm, rho = 2000 kg/m^3)
out=$("$granum" check load.toml --set simulation.dt_rayleigh_fraction=0.3 2>&1)
[[ $out == *"is 0.498 of the bonds' time scale"* ]] || { echo "$out" | grep warning; fail "no bond time-step warning for a granule file"; }

# --- bad granule files and plates inside the granule: run and check, exit 2, file and line or key
n=$(grep -c "" tiny.csv)
header=$(grep -c "^#" tiny.csv)
head -c $(($(wc -c < tiny.csv) - 20)) tiny.csv > cut_row.csv
head -n $((n - 50)) tiny.csv > cut_rows.csv
head -n 4 tiny.csv > cut_header.csv
sed '1s/.*/# granum granule 2/' tiny.csv > version2.csv
printf 'ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\nITEM: ATOMS id type x y z radius\n1 1 0.5 0.5 0.5 0.1\n' > dump.csv
printf '\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR\x00\x00\x01\x00' > binary.csv
sed 's/^point = \[0, 0, 1.02e-3\]/point = [0, 0, 0.9e-3]/' load_crush.toml > plate_inside.toml
grep -q "0.9e-3" plate_inside.toml || fail "plate_inside.toml not made"
sed 's/^point = \[0, 0, 2.02e-3\]/point = [0, 0, 1.5e-3]/' build_crush.toml > plate_cuts.toml
grep -q "1.5e-3" plate_cuts.toml || fail "plate_cuts.toml not made"
expect_bad() {  # NAME CASE FILE EXPECTED...: run and check both exit 2 and the message holds each
  local name=$1 case=$2 file=$3
  shift 3
  sed "s|^file = \"tiny.csv\"|file = \"$file\"|" "$case" > "bad_$name.toml"
  for cmd in check run; do
    local args=()
    [[ $cmd == run ]] && args=(--out "run_bad_$name" -q)
    local t0=$SECONDS
    out=$(timeout 60 "$granum" $cmd "bad_$name.toml" "${args[@]}" 2>&1)
    rc=$?
    [[ $rc -eq 2 ]] || { echo "$out" | head; fail "$name ($cmd): exit status $rc, expected 2"; }
    for want in "$@"; do
      [[ $out == *"$want"* ]] || { echo "$out" | head; fail "$name ($cmd): message lacks '$want'"; }
    done
    # a refusal comes before any step; the bound catches a run that went ahead (20 s flaked once
    # when the whole suite loaded the 2 cores)
    (( SECONDS - t0 < 45 )) || fail "$name ($cmd): took $((SECONDS - t0)) s to refuse"
  done
}
expect_bad missing load.toml no_such.csv "no_such.csv" "bad_missing.toml:"
expect_bad cut_row load.toml cut_row.csv "cut_row.csv:$n: the last line has no end of line: the file is truncated"
expect_bad cut_rows load.toml cut_rows.csv "cut_rows.csv:$((n - 50)): $((n - 50 - header - 1)) primaries, the header's count is 300"
expect_bad cut_header load.toml cut_header.csv "cut_header.csv:" "the header has no 'seed' line"
expect_bad version2 load.toml version2.csv "version2.csv:1: not a granum granule file" "found '# granum granule 2'"
expect_bad dump load.toml dump.csv "dump.csv:1: a LIGGGHTS/LAMMPS dump" "dump = " "bad_dump.toml:"
expect_bad binary load.toml binary.csv "binary.csv:2: byte 7 is 0x1a: a binary file" "bad_binary.toml:"
expect_bad plate_inside plate_inside.toml tiny.csv "lie in wall 'top'" "plate_inside.toml:" "into it"
expect_bad plate_cuts plate_cuts.toml tiny.csv "plate_cuts.toml:" "particles[1].granule.center = [0, 0, 0.001]" \
  "wall 'top'" "cuts the granule's sphere" "[crush] plate"
echo "granule input: ok"
