#!/usr/bin/env bash
# docs/case-file.md carries every key table exactly as `granum keys` prints it (key_table.hpp).
# Usage: docs_keys_test.sh GRANUM DOCS_PAGE_MD [SECTION]   (SECTION: `granum keys SECTION`, e.g.
# calibration for docs/calibration.md; default every case-file table)
set -u
granum=$1 doc=$2 section=${3:-}
"$granum" keys $section > /tmp/granum_keys.$$ || { echo "FAIL: granum keys"; exit 1; }
/usr/bin/python3 - /tmp/granum_keys.$$ "$doc" << 'PY'
import re, sys
gen, doc = open(sys.argv[1]).read(), open(sys.argv[2]).read()
blocks = re.findall(r"(<!-- keys:(\w+) .*?<!-- /keys:\2 -->\n)", gen, re.S)
fail = 0
for text, name in blocks:
    if text not in doc:
        print(f"FAIL: {sys.argv[2]} does not carry the current key table of [{name}]; paste `granum keys {name}`")
        fail = 1
print(f"{len(blocks)} key tables checked")
sys.exit(fail if blocks else 1)
PY
rc=$?
rm -f /tmp/granum_keys.$$
exit $rc
