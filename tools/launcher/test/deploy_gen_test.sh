#!/bin/sh
# deploy_gen_test.sh BUILD_DIR SOURCE_DIR: checks what bolter-deploy-gen writes for
# deploy/deployments/onboard.yaml.
#  1. The shipped copy deploy/hosts/onboard/ is exactly what the generator writes now.
#  2. With binaries staged under a prefix, `systemd-analyze verify` accepts every host's units
#     (the template through each instance the target wants) without a single complaint.
#  3. Structure: each host's target wants one unit per process of that host, each unit's
#     EnvironmentFile exists and names DDS files that exist; a secured deployment's files name
#     each participant's own identity.
#  4. Bad input is an error naming the problem (exit 2).
#  5. Bundles made with --pki: no bundle holds a private key other than its own host's
#     participants' (every file scanned for PEM and DER keys, matched by public key against the
#     PKI's), the CA key is in none, each holds all its own; every path the files name under the
#     prefix is a file of the installed bundle (or a binary), none names the PKI directory.
set -eu
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
gen=$build/tools/launcher/bolter-deploy-gen
deployment=$src/deploy/deployments/onboard.yaml
work=$(mktemp -d /tmp/bolter-deploy-gen-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
ok() { echo "ok: $*"; }

# 1. The shipped copy is current.
"$gen" "$deployment" --out "$work/shipped" >/dev/null
diff -r "$src/deploy/hosts/onboard" "$work/shipped" >"$work/diff" ||
  fail "deploy/hosts/onboard differs from bolter-deploy-gen's output (regenerate it, deploy/README.md): $(head -20 "$work/diff")"
ok "deploy/hosts/onboard is what bolter-deploy-gen writes"

# 2. systemd-analyze verify on a staged prefix.
stage=$work/stage
mkdir -p "$stage/bin"
for b in bolter-planner bolter-shaper bolter-joint-controller bolter-plant-emulator bolter-recorder; do
  path=$(find "$build/services" -name "$b" -type f -perm -u+x | head -1)
  [ -n "$path" ] || fail "$b is not built"
  ln -s "$path" "$stage/bin/$b"
done
"$gen" "$deployment" --out "$work/staged" --prefix "$stage" >/dev/null
command -v systemd-analyze >/dev/null 2>&1 ||
  fail "systemd-analyze is missing (package systemd; tools/setup-deps.sh installs it)"
for host in A B C; do
  units=$work/staged/$host/systemd
  wants=$(sed -n 's/^Wants=//p' "$units/bolter-$host.target")
  for w in $wants; do
    case "$w" in
      *@*.service) ln -sf "${w%@*}@.service" "$units/$w" ;;  # an instance of the template
    esac
  done
  out=$(cd "$units" && systemd-analyze verify --man=no "bolter-$host.target" $wants 2>&1) ||
    fail "systemd-analyze verify rejected host $host's units: $out"
  [ -z "$out" ] || fail "systemd-analyze verify complained about host $host's units: $out"
  ok "systemd-analyze verify accepts host $host's units ($(echo $wants | wc -w) units)"
done

# 3. Structure of the shipped copy.
expect_A="bolter-planner.service bolter-shaper.service"
expect_B="bolter-joint-controller@1.service bolter-joint-controller@2.service bolter-joint-controller@3.service bolter-joint-controller@4.service bolter-joint-controller@5.service bolter-joint-controller@6.service"
expect_C="bolter-plant-emulator.service bolter-recorder.service"
for host in A B C; do
  dir=$work/shipped/$host
  wants=$(sed -n 's/^Wants=//p' "$dir/systemd/bolter-$host.target" | tr '\n' ' ' | sed 's/ $//')
  eval expected=\$expect_$host
  [ "$wants" = "$expected" ] || fail "host $host's target wants '$wants', expected '$expected'"
  for w in $wants; do
    unit=$dir/systemd/$(echo "$w" | sed 's/@[0-9]*\.service/@.service/')
    [ -f "$unit" ] || fail "host $host: no unit file for $w"
    grep -q "^Restart=on-failure$" "$unit" || fail "$w: Restart= is not on-failure"
    grep -q "^PartOf=bolter-$host.target$" "$unit" || fail "$w: not part of bolter-$host.target"
    for line in Type=notify WatchdogSec=10 User=bolter ProtectSystem=strict NoNewPrivileges=yes; do
      grep -qx "$line" "$unit" || fail "$w: no $line"
    done
    # onboard.yaml is real time: the plant and the controllers run SCHED_FIFO from their units.
    case "$w" in
      bolter-plant-emulator.service|bolter-joint-controller@*)
        grep -qx "CPUSchedulingPolicy=fifo" "$unit" || fail "$w: not SCHED_FIFO" ;;
      *) if grep -q "^CPUSchedulingPolicy=" "$unit"; then fail "$w: SCHED_FIFO without need"; fi ;;
    esac
    env=$(sed -n 's|^EnvironmentFile=/opt/bolter/||p' "$unit")
    case "$w" in *@*) env=$(echo "$env" | sed "s/%i/$(echo "$w" | sed 's/.*@\([0-9]*\)\.service/\1/')/") ;; esac
    [ -f "$dir/$env" ] || fail "$w: environment file $env was not generated"
    for f in $(sed -n 's|^FASTRTPS_DEFAULT_PROFILES_FILE=/opt/bolter/||p; s|^CYCLONEDDS_URI=||p' "$dir/$env" |
               tr ',' '\n' | sed 's|^file:///opt/bolter/||'); do
      [ -f "$dir/$f" ] || fail "$w: $env names $f, which was not generated"
    done
  done
  ok "host $host: the target wants one unit per process, each with its DDS files"
done
grep -q '<Peer address="10.77.0.3"/>' "$work/shipped/A/etc/dds/A/cyclone.xml" ||
  fail "host A's Cyclone configuration does not list host C as a peer"
ok "peer lists name every host"

# 3b. A secured deployment: every process's files name its own identity under PREFIX/etc/pki.
secured=$src/tests/multihost/deployments/lockstep-cyclone-secure.yaml
"$gen" "$secured" --out "$work/secured" >/dev/null
env=$work/secured/B/etc/dds/B/joint_controller.4.env
grep -q "^CYCLONEDDS_URI=file:///opt/bolter/etc/dds/B/cyclone.xml,file:///opt/bolter/etc/dds/B/cyclone-security-joint_controller.4.xml$" "$env" ||
  fail "joint_controller.4.env does not chain its security fragment: $(cat "$env")"
grep -q "<IdentityCertificate>file:/opt/bolter/etc/pki/identities/joint_controller.4_cert.pem<" \
  "$work/secured/B/etc/dds/B/cyclone-security-joint_controller.4.xml" ||
  fail "joint_controller.4's Cyclone security fragment does not name its certificate"
grep -q "file:///opt/bolter/etc/pki/identities/planner_key.pem" "$work/secured/A/etc/dds/A/fast-planner.xml" ||
  fail "the planner's Fast DDS profile does not name its key"
grep -q "governance-encrypt.p7s" "$work/secured/A/etc/dds/A/fast-planner.xml" ||
  fail "the planner's Fast DDS profile does not use the encrypt governance"
ok "a secured deployment's files name each participant's own identity"

# 3c. Configuration elsewhere (--sysconfdir) and a named target (as cmake --install does).
"$gen" "$deployment" --out "$work/etc" --host C --sysconfdir /etc/bolter --target bolter.target >/dev/null
unit=$work/etc/C/systemd/bolter-plant-emulator.service
[ -f "$work/etc/C/systemd/bolter.target" ] || fail "--target bolter.target: no bolter.target written"
grep -qx "EnvironmentFile=/etc/bolter/dds/C/plant_emulator.env" "$unit" &&
  grep -qx "PartOf=bolter.target" "$unit" && grep -q -- "--params /etc/bolter/params/joints.yaml" "$unit" ||
  fail "--sysconfdir/--target not in the unit: $(cat "$unit")"
grep -Eq "^CYCLONEDDS_URI=file:///etc/bolter/dds/C/cyclone.xml(,file:///etc/bolter/dds/C/cyclone-security-plant_emulator.xml)?$" "$work/etc/C/etc/dds/C/plant_emulator.env" ||
  fail "--sysconfdir not in the environment file"
ok "--sysconfdir and --target"

# 4. Bad input.
if out=$("$gen" "$src/deploy/deployments/local.yaml" --out "$work/x" 2>&1); then
  fail "a single-host deployment was accepted"
fi
echo "$out" | grep -q "no 'hosts' section" || fail "unexpected message: $out"
if out=$("$gen" "$deployment" --out "$work/x" --host D 2>&1); then fail "--host D was accepted"; fi
echo "$out" | grep -q "unknown host 'D' (hosts: A, B, C)" || fail "unexpected message: $out"
if out=$("$gen" "$src/deploy/deployments/onboard-mixed.yaml" --out "$work/x" --pki "$work" 2>&1); then
  fail "--pki for an unsecured deployment was accepted"
fi
echo "$out" | grep -q "\-\-pki given but the deployment has no 'security' section" ||
  fail "unexpected message: $out"
if out=$("$gen" "$deployment" --out "$work/x" --target bolter.target 2>&1); then
  fail "--target for three hosts was accepted"
fi
echo "$out" | grep -q "give exactly one --host" || fail "unexpected message: $out"
ok "bad input is an error naming the problem"

# 5. Bundles with keys.
command -v openssl >/dev/null 2>&1 || fail "openssl is missing (tools/setup-deps.sh installs it)"
pki=$work/pki
"$src/tools/security/bolter-pki.sh" --out "$pki" --hosts "A B C" >/dev/null ||
  fail "bolter-pki.sh could not make a PKI"
# The participants of each host, from the deployment's description (deploy/README.md): the
# processes it runs and its launcher (console on A, monitor.<host> elsewhere).
own_A="planner shaper console"
own_B="joint_controller.1 joint_controller.2 joint_controller.3 joint_controller.4 joint_controller.5 joint_controller.6 monitor.B"
own_C="plant_emulator recorder monitor.C"
pubkey() {  # pubkey FILE: SHA-256 of the public key of the private key in FILE (PEM or DER)
  { openssl pkey -in "$1" -pubout 2>/dev/null || openssl pkey -inform DER -in "$1" -pubout 2>/dev/null; } |
    sha256sum | cut -d' ' -f1
}
known=$work/known-keys
: >"$known"
echo "$(pubkey "$pki/ca_key.pem") CA" >>"$known"
for k in "$pki"/identities/*_key.pem; do
  echo "$(pubkey "$k") $(basename "$k" _key.pem)" >>"$known"
done
empty=$(printf '' | sha256sum | cut -d' ' -f1)
keys_in() {  # keys_in DIR: "<identity or UNKNOWN> <file>" for every private key in any file
  find "$1" -type f | sort | while read -r f; do
    # Each PEM private-key block on its own (a file may hold several), else the file itself
    # when it is a DER key or named like a key file.
    rm -f "$work"/block.*
    awk -v out="$work/block." '/-----BEGIN [A-Z ]*PRIVATE KEY-----/ { n++; on = 1 }
      on { print > (out n) } /-----END [A-Z ]*PRIVATE KEY-----/ { on = 0 }' "$f"
    blocks=$(ls "$work"/block.* 2>/dev/null || true)
    if [ -z "$blocks" ]; then
      is_key=0
      openssl pkey -inform DER -in "$f" -noout 2>/dev/null && is_key=1
      case "$(basename "$f")" in *key*) is_key=1 ;; esac  # a key file by name must match too
      [ "$is_key" = 1 ] || continue
      blocks=$f
    fi
    for blk in $blocks; do
      fp=$(pubkey "$blk")
      id=$(awk -v fp="$fp" '$1 == fp { print $2 }' "$known")
      [ "$fp" != "$empty" ] && [ -n "$id" ] || id=UNKNOWN
      echo "$id $f"
    done
  done
}
# The scan finds keys where there are: in the PKI itself, the CA's and every identity's.
n_pki=$(keys_in "$pki" | wc -l)
keys_in "$pki" | grep -q "^CA " || fail "the key scan does not find the CA key in the PKI"
[ "$n_pki" -eq "$(wc -l <"$known")" ] ||
  fail "the key scan finds $n_pki keys in the PKI, expected $(wc -l <"$known")"
ok "the key scan finds the CA's and all $(($(wc -l <"$known") - 1)) identities' keys in the PKI"

"$gen" "$deployment" --out "$work/bundles" --pki "$pki" >/dev/null ||
  fail "bolter-deploy-gen --pki failed"
for host in A B C; do
  b=$work/bundles/$host
  eval own=\$own_$host
  found=$(keys_in "$b")
  echo "$found" | sed "s|$b/||; s/^/  $host: /"
  echo "$found" | while read -r id f; do
    [ -n "$id" ] || continue
    case " $own " in
      *" $id "*) ;;
      *) fail "host $host's bundle holds the private key of '$id' ($f)" ;;
    esac
    [ "$(stat -c %a "$f")" = 600 ] || fail "$f is readable by others ($(stat -c %a "$f"))"
  done
  for id in $own; do
    echo "$found" | grep -q "^$id " || fail "host $host's bundle lacks its own '$id' key"
    [ -f "$b/etc/pki/identities/${id}_cert.pem" ] || fail "host $host: no certificate of '$id'"
  done
  [ "$(echo "$found" | wc -l)" -eq "$(echo $own | wc -w)" ] ||
    fail "host $host's bundle holds $(echo "$found" | wc -l) keys, expected $(echo $own | wc -w)"
  find "$b" -type f -exec cmp -s "$pki/ca_key.pem" {} \; -print | grep -q . &&
    fail "host $host's bundle holds a copy of the CA key"
  for f in ca_cert.pem governance-encrypt.p7s permissions.p7s; do
    cmp -s "$pki/$f" "$b/etc/pki/$f" || fail "host $host's bundle lacks the PKI's $f"
  done
  grep -rqF "$pki" "$b" && fail "host $host's bundle names the PKI directory $pki"
  # Every path under the prefix: a file of the bundle installed at PREFIX/etc, or a binary.
  grep -rhoE '/opt/bolter/[^ "<>,]*' "$b" | sort -u | while read -r p; do
    case "$p" in
      /opt/bolter/bin/*|/opt/bolter/share/doc/*) ;;
      /opt/bolter/etc/*)
        rel=$(echo "${p#/opt/bolter/}" | sed 's/%i/1/')
        [ -f "$b/$rel" ] || fail "host $host: $p is named but not in the bundle" ;;
      *) fail "host $host: $p is outside the bundle's etc and bin" ;;
    esac
  done
  ok "host $host's bundle: only its own keys ($own), no CA key, every named path inside it"
done

# A PKI without one of a host's identities: an error naming the file.
cp -r "$pki" "$work/pki-short"
rm "$work/pki-short/identities/joint_controller.4_key.pem"
if out=$("$gen" "$deployment" --out "$work/x" --pki "$work/pki-short" 2>&1); then
  fail "a PKI without joint_controller.4's key was accepted"
fi
echo "$out" | grep -q "joint_controller.4_key.pem is missing" || fail "unexpected message: $out"
ok "a PKI lacking a host's identity is an error naming the file"
echo "PASS"
