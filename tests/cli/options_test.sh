#!/usr/bin/env bash
# The job options from one table: docs/OPTIONS.md is `remesh-client options --markdown`; every
# option of `options --json` is a flag of run, submit and batch (long and short names), and a
# value outside its range or choices is refused by `run` with one line naming the flag (the
# short one where the option has one).
# Usage: options_test.sh BIN_DIR WORK_DIR OPTIONS_MD
set -uo pipefail
CLIENT=$(cd "$1" && pwd)/remesh-client
WORK=$2
DOC=$3
rm -rf "$WORK" && mkdir -p "$WORK"
cd "$WORK" || exit 1
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

"$CLIENT" options --markdown >options.md || fail "options --markdown: exit $?"
if ! diff -u "$DOC" options.md >options.diff; then
  fail "docs/OPTIONS.md is not the table: regenerate it with 'remesh-client options --markdown > docs/OPTIONS.md': $(head -n 20 options.diff)"
fi
"$CLIENT" options --json >options.json || fail "options --json: exit $?"
"$CLIENT" generate icosphere in.obj --n 1 || fail "generate"
for sub in run submit batch; do "$CLIENT" "$sub" --help >"help_$sub.txt" 2>&1; done

# One case per line: NAME|FLAG|VALUE|EXPECTED-ERROR-PATTERN (VALUE empty for the help checks).
python3 - options.json >cases.txt <<'PY' || fail "options.json does not parse"
import json, sys
opts = json.load(open(sys.argv[1]))
assert len(opts) >= 21, len(opts)
for o in opts:
    for key in ("name", "flags", "type", "default", "min", "max", "choices", "help"):
        assert key in o, (o.get("name"), key)
    flag = o["flags"][-1]
    if o["type"] in ("int", "real") and o["min"] is not None:
        below = o["min"] - 1 if o["type"] == "int" else o["min"] - 0.5
        if below == 0 and o.get("zero_means"):
            below = -1
        print(f'{o["name"]}|{flag}|{below:g}|out of range')
    if o["type"] in ("int", "real") and o["max"] is not None:
        print(f'{o["name"]}|{flag}|{o["max"] + 1:g}|out of range')
    if o["type"] == "choice":
        print(f'{o["name"]}|{flag}|no-such-choice|unknown value')
    if o["type"] == "int":
        print(f'{o["name"]}|{flag}|1.5|not an integer')
    for f in o["flags"]:
        print(f'{o["name"]}|{f}||help')
PY
[[ -s cases.txt ]] || fail "no cases from options.json"
n=0
while IFS='|' read -r name flag value pattern; do
  n=$((n + 1))
  if [[ $pattern == help ]]; then
    for sub in run submit batch; do
      grep -qE -- "(^|[ ,])$flag([ ,]|$)" "help_$sub.txt" || fail "$name: $flag not in '$sub --help'"
    done
    continue
  fi
  "$CLIENT" run in.obj out.obj --quiet "$flag=$value" >case.out 2>case.err
  rc=$?
  if [[ $rc -ne 1 || $(wc -l <case.err) -ne 1 ]] || ! grep -q -- "^remesh-client: error: $flag: .*$pattern" case.err; then
    fail "$name: run $flag=$value: exit $rc, want 1 and one line '$flag: ... $pattern': $(cat case.err)"
  fi
done <cases.txt
[[ -e out.obj ]] && fail "a refused run wrote out.obj"
echo "$n cases"
if [[ $failures -ne 0 ]]; then echo "$failures failure(s)"; exit 1; fi
echo "all options checks passed"
