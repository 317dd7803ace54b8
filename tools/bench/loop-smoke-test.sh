#!/bin/sh
# loop-smoke-test.sh TOOL: runs bolter-bench-loop briefly on each transport, lockstep and real
# time, and checks that every run completes and prints its figures. No timing is asserted.
set -eu
tool=$1
fail() { echo "loop smoke: $*" >&2; exit 1; }
run() {
  out=$("$tool" "$@") || fail "exit $? for: $*"
  echo "$out"
  echo "$out" | grep -q '^RESULT ' || fail "no RESULT for: $*"
}
for t in udp cyclone fast; do
  run --plant $t --controllers $t --mode lockstep --ticks 500 --warmup 100
  echo "$out" | grep -Eq 'ticks=500 .*ticks_per_s=[0-9]' || fail "$t lockstep: no rate"
done
run --plant cyclone --controllers cyclone,cyclone,cyclone,fast,fast,fast --ticks 500 --warmup 200
run --plant cyclone --controllers cyclone --qos reliable --ticks 500 --warmup 100
run --plant udp --controllers udp --mode realtime --rate 500 --ticks 250 --warmup 50
echo "$out" | grep -Eq 'mode=realtime ticks=250 on_time=[0-9]+ .*latency_p99_us=[0-9.]+' ||
  fail "realtime: figures missing"
# Bad input names the problem.
if err=$("$tool" --controllers udp,udp 2>&1); then fail "six controllers not enforced"; fi
echo "$err" | grep -q "one transport or six" || fail "unclear error: $err"
echo "loop smoke: ok"
