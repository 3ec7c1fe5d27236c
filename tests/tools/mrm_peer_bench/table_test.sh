#!/usr/bin/env bash
# SPDX-License-Identifier: Apache-2.0
# mrm-peer-bench prints its table: a header and one row for each arm, planar
# and spatial, each with a MuJoCo setting chosen and finite figures.
# usage: table_test.sh MRM_PEER_BENCH SOURCE_DIR
set -euo pipefail
bin=$1
root=$2
out=$("$bin" --config "$root/config/bench_2joint.yaml" --agree-seconds 0.3 --cost-seconds 0.2 \
  --repeats 1)
echo "$out"
rows=$(grep -c '^| bench_2joint.yaml \(planar\|spatial\) | 2 |' <<<"$out" || true)
[[ $rows -eq 2 ]] || { echo "FAIL: expected 2 rows of bench_2joint.yaml, got $rows" >&2; exit 1; }
if grep -q 'nan\|inf' <<<"$out"; then echo "FAIL: a figure is not finite" >&2; exit 1; fi
# every row names one of MuJoCo's integrators with its steps a period
bad=$(grep '^| bench' <<<"$out" | grep -vc '| \(Euler\|implicit\|RK4\) x[0-9]* |' || true)
[[ $bad -eq 0 ]] || { echo "FAIL: $bad rows without a MuJoCo setting" >&2; exit 1; }
echo "table_test: ok"
