#!/usr/bin/env bash
# recorder_disk_full.sh BUILD_DIR SOURCE_DIR: the recorder's disk fills up during a run (ctest
# label "faults", in its own network namespace; the disk is an 8 MiB tmpfs in a mount namespace
# of the test's own).
#   The whole system in real time (deploy/deployments/local-realtime.yaml, recorder included,
#   writing into the small file system with --runs-dir; --keep-going) moves every joint; the
#   full system records about 1 MB/s, so the file system is full within seconds.
# Expected: the recorder says so ("recording stopped: ... full", naming the file and how many
# samples it keeps) and exits 1; the file keeps exactly what the recorder committed before (the
# last count of its --commit-log) and reads like a crashed recording (bolter-bag info: exit 0,
# INCOMPLETE); the rest of the system goes on: the launcher reports the recorder's crash and
# nothing else, the plant runs every tick of the scenario and every joint ends within 2 % of
# its step at its target.
set -euo pipefail
build=$1; src=$2
if [ -z "${BOLTER_DISK_FULL_INNER:-}" ]; then
  # A mount namespace of our own: the tmpfs vanishes with the test whatever happens.
  exec unshare -m --propagation private env BOLTER_DISK_FULL_INNER=1 "$0" "$@"
fi
work=$(mktemp -d /tmp/bolter-diskfull-XXXXXX)
launcher=""
cleanup() {
  [ -z "$launcher" ] || kill -INT "$launcher" 2>/dev/null || true
  wait 2>/dev/null || true
  umount "$work/disk" 2>/dev/null || true
  if [ -n "${BOLTER_KEEP_TEST_DIR:-}" ]; then echo "kept $work" >&2; else rm -rf "$work"; fi
}
trap cleanup EXIT
fail() { echo "recorder_disk_full: FAIL: $*" >&2; tail -n 40 "$work/launch.log" >&2 || true; exit 1; }

mkdir -p "$work/disk"
mount -t tmpfs -o size=8m tmpfs "$work/disk" || fail "cannot mount a tmpfs (needs root)"
sed -e "s|^params: .*|params: $src/deploy/params/joints.yaml|" -e "s|^transport_profile: \(.*\)|transport_profile: $src/deploy/deployments/\1|" -e "s|^geometry: \([^ ]*\).*|geometry: $src/deploy/deployments/\1|" \
    -e "s|--expect, bolter/valve_command=6\]|--expect, bolter/valve_command=6, --commit-log, $work/commits.log]|" \
    "$src/deploy/deployments/local-realtime.yaml" >"$work/deployment.yaml"
grep -q -- "--commit-log" "$work/deployment.yaml" || fail "cannot give the recorder a commit log"

target="0.20 0.45 0.20 0.45 0.45 0.20"
printf '0.0 move %s duration 1\n6.0 end\n' "$target" >"$work/move.txt"
rc=0
"$build/tools/launcher/bolter-launch" "$work/deployment.yaml" --scenario "$work/move.txt" \
  --run-dir "$work/run" --runs-dir "$work/disk/runs" --keep-going >"$work/launch.log" 2>&1 || rc=$?

grep -q "bolter-recorder: error: recording stopped: .*full.*; $work/disk/runs/.*/run.bag keeps the [0-9]* samples" "$work/launch.log" ||
  fail "the recorder did not say that its disk is full"
grep -q "process 'recorder' (pid [0-9]*) ended unexpectedly: exit 1" "$work/launch.log" ||
  fail "the launcher did not report the recorder's exit 1"
grep -q "1 crash(es) during the run, not restarted (--keep-going): recorder$" "$work/launch.log" ||
  fail "another process than the recorder crashed"
[ "$rc" -eq 1 ] || fail "the launcher exited $rc, expected 1 (a crash under --keep-going)"
bag=$(find "$work/disk/runs" -name run.bag)
[ -n "$bag" ] || fail "no recording on the small file system"
committed=$(sed -n 's/^committed //p' "$work/commits.log" | tail -n 1)
[ -n "$committed" ] && [ "$committed" -gt 0 ] || fail "the recorder committed nothing before the disk was full"
info=$("$build/tools/bag/bolter-bag" info "$bag" 2>&1) || fail "bolter-bag info cannot read the recording: $info"
grep -q "^state: *INCOMPLETE" <<<"$info" || fail "the recording is not marked incomplete: $(head -5 <<<"$info")"
samples=$(sed -n 's/^samples: *\([0-9]*\) .*/\1/p' <<<"$info")
[ "$samples" = "$committed" ] ||
  fail "the recording holds $samples samples, the recorder committed $committed"
echo "recorder_disk_full: the recorder stopped on a full disk; the recording keeps its $committed committed samples"

# The rest of the system: the plant ran to the scenario's end, every joint reached its target.
grep -q "SUMMARY plant_emulator mode=realtime ticks=6000 " "$work/launch.log" ||
  fail "the plant did not run the scenario's 6000 ticks"
[ -f "$work/run/plant.csv" ] || fail "no plant recording"
awk -F, -v target="$target" '
  NR == 1 { next }
  NR == 2 { for (j = 1; j <= 6; j++) q0[j] = $(3 + 6 * (j - 1)) }
  { for (j = 1; j <= 6; j++) q[j] = $(3 + 6 * (j - 1)) }
  END {
    split(target, t, " ")
    for (j = 1; j <= 6; j++) {
      step = t[j] - q0[j]; err = (q[j] - t[j]) / step; if (err < 0) err = -err
      printf "joint %d: %.4f -> %.4f m, final error %.2f %% of the step\n", j, q0[j], q[j], 100 * err
      if (err > 0.02) bad = 1
    }
    exit bad
  }' "$work/run/plant.csv" || fail "a joint did not reach its target"
echo "recorder_disk_full: ok"
