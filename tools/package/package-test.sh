#!/usr/bin/env bash
# tools/package/package-test.sh [BUILD_DIR]: the Debian package of a built tree, installed and
# used as a user would, with the source and build trees out of reach.
#  1. tools/package.sh builds it; its Depends come from dpkg-shlibdeps; it holds the programs,
#     share/bolter, libexec/bolter/bolter-isolated, the units and /etc/bolter (as conffiles),
#     and no test or benchmark.
#  2. apt-get installs it (dependencies resolved); postinst made the system user bolter.
#  3. In a private mount namespace with empty tmpfs over the source and build directories:
#     no installed binary names either tree; the installed bolter-launch runs the installed
#     single-host deployment (system.yaml: recorder included) with the installed demo scenario
#     through the installed bolter-isolated and ends OK; bolter-bag reads its recording;
#     bolter-analyze answers; systemd-analyze verify accepts the installed units.
#  4. apt-get purge removes it again (also when a step fails).
# Needs root (apt, unshare), as in CI. Refuses to run when bolter is installed already.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
fail() { echo "FAIL: $*" >&2; exit 1; }
ok() { echo "ok: $*"; }
t0=$(date +%s)

[ "$(id -u)" -eq 0 ] || fail "needs root (apt-get install, mount namespaces)"
for tool in apt-get dpkg-deb unshare systemd-analyze python3; do
  command -v "$tool" >/dev/null || fail "$tool is missing (tools/setup-deps.sh installs it)"
done
if dpkg-query -W -f='${Status}' bolter 2>/dev/null | grep -q "install ok installed"; then
  fail "the package bolter is installed already; remove it first (apt-get purge bolter)"
fi

# 1. Build the package.
"$root/tools/package.sh" "$build" >/dev/null
deb=$(ls "$build"/package/bolter_*.deb)
depends=$(dpkg-deb -f "$deb" Depends)
for lib in libfastrtps libddsc libsystemd0 libyaml-cpp libsqlite3 libstdc++6 iproute2 util-linux; do
  case "$depends" in *"$lib"*) ;; *) fail "Depends lacks $lib: $depends" ;; esac
done
ok "Depends (dpkg-shlibdeps): $depends"
contents=$(dpkg-deb -c "$deb" | awk '{print $6}' | sed 's|^\./|/|')
for f in /usr/bin/bolter-launch /usr/bin/bolter-planner /usr/bin/bolter-shaper \
  /usr/bin/bolter-joint-controller /usr/bin/bolter-plant-emulator /usr/bin/bolter-recorder /usr/bin/bolter-bridge \
  /usr/bin/bolter-console /usr/bin/bolter-bag /usr/bin/bolter-analyze /usr/bin/bolter-deploy-gen \
  /usr/libexec/bolter/bolter-isolated /usr/share/bolter/dds/cyclonedds-loopback.xml \
  /usr/share/bolter/dds/cyclonedds-recorder.xml /usr/share/bolter/deployments/system.yaml \
  /usr/share/bolter/scenarios/demo.txt /usr/share/bolter/params/joints.yaml \
  /usr/lib/systemd/system/bolter.target /usr/lib/systemd/system/bolter-joint-controller@.service \
  /usr/lib/sysusers.d/bolter.conf /etc/bolter/params/joints.yaml /etc/bolter/dds/local/planner.env; do
  grep -qx "$f" <<<"$contents" || fail "the package lacks $f"
done
if grep -E '_test$|bench|/tests?/' <<<"$contents"; then fail "the package holds tests or benchmarks"; fi
conffiles=$(dpkg-deb -I "$deb" conffiles)
grep -qx /etc/bolter/params/joints.yaml <<<"$conffiles" || fail "/etc/bolter/params/joints.yaml is not a conffile"
[ -z "$(grep -v '^/etc/' <<<"$conffiles")" ] || fail "conffiles outside /etc: $conffiles"
ok "the package holds the programs, data, units and configuration ($(wc -l <<<"$contents") entries, $(du -k "$deb" | cut -f1) KiB)"

# 2. Install it; remove it whatever happens next.
trap 'apt-get purge -y -qq bolter >/dev/null 2>&1 || true' EXIT
DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "$deb" >/dev/null ||
  fail "apt-get install $deb failed"
user=$(getent passwd bolter) || fail "postinst did not create the user bolter"
uid=$(cut -d: -f3 <<<"$user")
[ "$uid" -lt 1000 ] || fail "bolter is not a system user (uid $uid)"
ok "installed; system user bolter (uid $uid)"

# 3. Use it with the trees hidden.
work=$(mktemp -d /tmp/bolter-package-test.XXXXXX)
chmod 755 "$work"
unshare -m -- env SRC="$root" BUILD="$build" WORK="$work" bash -euo pipefail -c '
  fail() { echo "FAIL: $*" >&2; exit 1; }
  mount -t tmpfs tmpfs "$BUILD"
  mount -t tmpfs tmpfs "$SRC"
  [ ! -e "$SRC/deploy" ] && [ ! -e "$BUILD/CMakeCache.txt" ] || fail "the trees are still visible"
  for b in /usr/bin/bolter-* /usr/libexec/bolter/bolter-isolated; do
    if grep -qF "$SRC" "$b"; then fail "$b names the source tree $SRC"; fi
    if grep -qF "$BUILD" "$b"; then fail "$b names the build tree $BUILD"; fi
  done
  echo "ok: no installed program names the source or build tree"
  cd "$WORK"
  # Not inside a network namespace: bolter-launch re-execs through bolter-isolated itself.
  [ -z "${BOLTER_ISOLATED_NETNS:-}" ] || fail "already inside bolter-isolated"
  out=$(/usr/bin/bolter-launch /usr/share/bolter/deployments/system.yaml \
          --scenario /usr/share/bolter/scenarios/demo.txt --run-dir "$WORK/run" --runs-dir "$WORK/runs" --quiet 2>&1) ||
    fail "installed bolter-launch failed: $(tail -30 <<<"$out")"
  tail -1 <<<"$out" | grep -qx "bolter-launch: OK" || fail "the demo did not end OK: $(tail -10 <<<"$out")"
  for p in plant_emulator shaper planner recorder joint_controller.1 joint_controller.6; do
    grep -q "READY" <<<"$(grep "$p" <<<"$out")" || fail "no READY line of $p: $(head -40 <<<"$out")"
  done
  echo "ok: installed bolter-launch ran system.yaml with the demo scenario: OK"
  # The recorder names its file itself (--out-dir: run-<UTC>.bag), in runs/latest/.
  bags=$(find "$WORK/runs/latest/" -name "run-*.bag")
  [ "$(wc -w <<<"$bags")" -eq 1 ] || fail "expected one recording in runs/latest/, found: $bags"
  info=$(/usr/bin/bolter-bag info "$bags" 2>&1) || fail "bolter-bag info: $info"
  grep -q "bolter/joint_state" <<<"$info" || fail "the recording has no joint states: $info"
  echo "ok: bolter-bag reads the recording"
  j=$(/usr/bin/bolter-analyze step --plant paper --controller pd:kp=0.3,kd=0.05 --json) ||
    fail "bolter-analyze step failed"
  # The plant integrates: a stable loop ends at the setpoint (no number from an earlier run).
  python3 -c "import json,sys; j=json.loads(sys.argv[1]); assert j[\"stable\"] is True and abs(j[\"steady_state_error\"]) < 1e-5, j" "$j" ||
    fail "bolter-analyze step: $j"
  echo "ok: bolter-analyze step"
  cd /usr/lib/systemd/system
  wants=$(sed -n "s/^Wants=//p" bolter.target)
  [ "$(wc -w <<<"$wants")" -eq 10 ] || fail "bolter.target wants $(wc -w <<<"$wants") units, expected 10: $wants"
  v=$(systemd-analyze verify --man=no bolter.target $wants 2>&1) || fail "systemd-analyze verify: $v"
  [ -z "$v" ] || fail "systemd-analyze verify complained: $v"
  echo "ok: systemd-analyze verify accepts bolter.target and its 10 units"
'
rm -rf "$work"

# 4. Remove it.
apt-get purge -y -qq bolter >/dev/null || fail "apt-get purge bolter failed"
trap - EXIT
[ ! -e /usr/bin/bolter-launch ] && [ ! -e /usr/lib/systemd/system/bolter.target ] &&
  [ ! -e /etc/bolter/params/joints.yaml ] || fail "files left after apt-get purge"
ok "removed (package stage: $(($(date +%s) - t0)) s)"
