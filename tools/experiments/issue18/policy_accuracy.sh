#!/usr/bin/env bash
# Issue 18 exploration (docs/design/slack-webs.md): not part of the library.
HERE=$(cd "$(dirname "$0")" && pwd); OUT=${OUT:-$PWD/out/issue18}; mkdir -p "$OUT"; cd "${TREE:?set TREE to a worktree of 1971b03 with active_set_policies.diff applied}"
run() { name=$1; shift; PYTHONPATH=$TREE timeout 300 python $HERE/policy_run.py "$@" --json $OUT/acc_$name.json > $OUT/acc_$name.log 2>&1; echo "$name rc=$?" >> $OUT/acc.done; }
run d4_rk --divisions 4 --spins 5 --explicit
run d4_default --divisions 4 --spins 5
run d4_hyst --divisions 4 --spins 5 --eps-h 1e-6
run d4_catch --divisions 4 --spins 5 --resolve catch
run d4_catch_hyst --divisions 4 --spins 5 --resolve catch --eps-h 1e-6
run d10_rk --divisions 10 --spins 0.5 --explicit
run d10_default --divisions 10 --spins 0.5
run d10_hyst --divisions 10 --spins 0.5 --eps-h 1e-6
run d10_catch_hyst --divisions 10 --spins 0.5 --resolve catch --eps-h 1e-6
run d10_catch --divisions 10 --spins 0.5 --resolve catch
