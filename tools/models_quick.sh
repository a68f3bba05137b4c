#!/usr/bin/env bash
# Run every model script of a checkout with --quick, its outputs under OUT/NAME/.
#   tools/models_quick.sh TREE OUT [NAME ...]    (see tools/compare_npz.py)
set -u
tree=$(cd "$1" && pwd); out=$2; shift 2
mkdir -p "$out"; out=$(cd "$out" && pwd)
models=${*:-$(cd "$tree/models" && ls *.py | sed 's/\.py$//')}
for m in $models; do
  (cd "$tree" && PYTHONPATH=$tree MPLBACKEND=Agg timeout 900 python "models/$m.py" --quick \
    --out "$out/$m" > "$out/$m.log" 2>&1; echo "$m rc=$?")
done
