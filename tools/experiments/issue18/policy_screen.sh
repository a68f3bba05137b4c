#!/usr/bin/env bash
# Issue 18 exploration (docs/design/slack-webs.md): not part of the library.
HERE=$(cd "$(dirname "$0")" && pwd); OUT=${OUT:-$PWD/out/issue18}; mkdir -p "$OUT"; cd "${TREE:?set TREE to a worktree of 1971b03 with active_set_policies.diff applied}"
run() { name=$1; shift; PYTHONPATH=$TREE timeout 200 python $HERE/policy_run.py --divisions 10 --robots 4 --spins 10 "$@" --json $OUT/s10_$name.json > $OUT/s10_$name.log 2>&1; echo "$name rc=$?" >> $OUT/screen.done; }
run default
run hyst1e-6 --eps-h 1e-6
run si1 --switch-iterations 1
run jacnone --jac none
run thr10 --threshold 10.5
run hyst1e-8 --eps-h 1e-8
run catch --resolve catch
run catch_hyst1e-6 --resolve catch --eps-h 1e-6
run jes --jacobian-every-step 1
run catch_hyst_jes --resolve catch --eps-h 1e-6 --jacobian-every-step 1
