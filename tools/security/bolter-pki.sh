#!/bin/sh
# bolter-pki.sh --out DIR [--hosts "A B C"] [--controllers N] [--arms "right left"] [--days N]
#                [--test-intruders] [--bench]
#
# Makes the DDS Security files of a bolter deployment with OpenSSL (README.md beside this):
#   DIR/ca_cert.pem, ca_key.pem           the CA (identity CA and permissions CA), EC P-256
#   DIR/identities/<id>_cert.pem, _key.pem one identity per participant: planner, shaper,
#                                          plant_emulator, joint_controller.1..N, recorder
#                                          (reads every topic, writes only its heartbeat), console (the
#                                          operator; also the launcher that drives a scenario),
#                                          monitor.<host> (other hosts' launchers; read only);
#                                          with --arms, per arm ARM.planner, ARM.shaper,
#                                          ARM.plant_emulator, ARM.joint_controller.1..N too
#   DIR/governance-encrypt.p7s             control topics encrypted, the rest signed
#   DIR/governance-sign.p7s                every topic signed (authenticated, not secret)
#   DIR/permissions.p7s                    every identity's grant, default DENY
# Documents are signed S/MIME (text) by the CA; the .xml sources stay beside them. They have no
# <?xml?> declaration: Cyclone 0.10's parser of signed documents rejects one.
# --test-intruders also makes what the tests attack with: identities/intruder (our CA, a grant
# that may only subscribe) and DIR/rogue/ (a second, self-made CA: rogue identity, governance
# and permissions signed by it).
# --bench adds identities/bench for tools/security/bench.sh: it may publish and subscribe the
# round-trip benchmark's topics bench_*, which are then protected like the control topics.
# --arms names the machine's booms (a deployment's `arms:`, whose processes are named
# "{arm}.<service>"): each boom's identities are granted that boom's topics only
# (bolter/ARM/..., common/transport/README.md), so that one boom's processes can neither command
# nor read the other's loop; the planner, console, recorder and monitors (one for the machine)
# are granted every boom's.
# The private keys are written 0600; keep DIR off version control.
set -eu
set -f  # topic expressions hold "*": no filename expansion anywhere

out=""
hosts="A B C"
controllers=6
days=3650
intruders=0
bench=0
arms=""
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out=$2; shift 2 ;;
    --hosts) hosts=$2; shift 2 ;;
    --controllers) controllers=$2; shift 2 ;;
    --days) days=$2; shift 2 ;;
    --test-intruders) intruders=1; shift ;;
    --bench) bench=1; shift ;;
    --arms) arms=$2; shift 2 ;;
    -h|--help) sed -n '2,30p' "$0"; exit 0 ;;
    *) echo "bolter-pki: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || { echo "bolter-pki: --out DIR is required" >&2; exit 2; }
command -v openssl >/dev/null 2>&1 || { echo "bolter-pki: openssl is missing" >&2; exit 2; }
case "$controllers" in ''|*[!0-9]*) echo "bolter-pki: --controllers: '$controllers' is not a number" >&2; exit 2 ;; esac
for h in $hosts; do
  case "$h" in *[!A-Za-z0-9_-]*) echo "bolter-pki: --hosts: '$h' is not a host name" >&2; exit 2 ;; esac
done
# An arm's name as the transport takes it (arm_name_error): a-z first, then a-z, 0-9, '_'.
for a in $arms; do
  case "$a" in
    [a-z]*) case "$a" in *[!a-z0-9_]*) bad=1 ;; *) bad=0 ;; esac ;;
    *) bad=1 ;;
  esac
  [ "$bad" = 0 ] && [ ${#a} -le 16 ] ||
    { echo "bolter-pki: --arms: '$a' is not an arm name (1 to 16 of a-z, 0-9, '_', a letter first)" >&2; exit 2; }
done

# Subject names: O and C fixed, CN = the identity. Permissions name them in RFC 2253 order.
org="bolter"
country="DE"
domain_min=0
domain_max=230  # Cyclone 0.10 rejects larger ids in the documents
umask 077
mkdir -p "$out/identities"
log() { echo "bolter-pki: $*"; }

# The machine's topics, one for all booms; every other topic is per arm, bolter/ARM/... on the
# wire (the transport's catalogue, common/transport/src/catalogue.cpp).
machine_topics="bolter/heartbeat bolter/emergency_stop bolter/run_event bolter/run_command bolter/transport_profile"
on_arm() {  # on_arm ARM TOPIC... -> each per-arm topic (or expression) as ARM's
  _arm=$1
  shift
  for _t in "$@"; do
    _base=${_t%%/[0-9*]*}  # bolter/joint_state/3, bolter/reference/* -> their topic
    case " $machine_topics " in
      *" $_base "*) printf '%s\n' "$_t" ;;
      *) case "$_t" in bolter/*) printf 'bolter/%s/%s\n' "$_arm" "${_t#bolter/}" ;; *) printf '%s\n' "$_t" ;; esac ;;
    esac
  done
}
every_arm() {  # every_arm TOPIC... -> the topics as they are and as every arm's, once each
  { printf '%s\n' "$@"; for _a in $arms; do on_arm "$_a" "$@"; done; } | awk '!seen[$0]++'
}

# --- certificate authority -----------------------------------------------------------------
make_ca() {  # make_ca DIR CN
  openssl ecparam -name prime256v1 -genkey -noout -out "$1/ca_key.pem"
  openssl req -x509 -new -key "$1/ca_key.pem" -sha256 -days "$days" \
    -subj "/C=$country/O=$org/CN=$2" -out "$1/ca_cert.pem" 2>/dev/null
}
make_identity() {  # make_identity CA_DIR ID OUT_DIR
  openssl ecparam -name prime256v1 -genkey -noout -out "$3/$2_key.pem"
  openssl req -new -key "$3/$2_key.pem" -subj "/C=$country/O=$org/CN=$2" -out "$3/$2.csr"
  openssl x509 -req -in "$3/$2.csr" -CA "$1/ca_cert.pem" -CAkey "$1/ca_key.pem" \
    -CAcreateserial -sha256 -days "$days" -out "$3/$2_cert.pem" 2>/dev/null
  rm -f "$3/$2.csr"
}
sign() {  # sign CA_DIR FILE.xml -> FILE.p7s
  openssl smime -sign -in "$2" -text -out "${2%.xml}.p7s" -signer "$1/ca_cert.pem" \
    -inkey "$1/ca_key.pem"
}

[ -f "$out/ca_key.pem" ] || make_ca "$out" "bolter CA"
log "CA: $out/ca_cert.pem"

boom_ids() {  # boom_ids PREFIX: a boom's loop, its identities named PREFIX<service>
  printf '%s ' "${1}planner" "${1}shaper" "${1}plant_emulator"
  j=1
  while [ "$j" -le "$controllers" ]; do printf '%s ' "${1}joint_controller.$j"; j=$((j + 1)); done
}
ids="$(boom_ids "")recorder console"
for h in $hosts; do ids="$ids monitor.$h"; done
for a in $arms; do ids="$ids $(boom_ids "$a.")"; done
[ "$intruders" = 1 ] && ids="$ids intruder"
[ "$bench" = 1 ] && ids="$ids bench"
for id in $ids; do make_identity "$out" "$id" "$out/identities"; done
log "identities: $ids"

# --- governance ----------------------------------------------------------------------------
# Control topics: the closed loop's and the operator's (goal -> setpoint -> reference -> valve
# command, joint state back) and the run control that gates the loop. (Signed only, Fast DDS's
# plant emulator could not decode the launcher's run commands: "Error decoding encoded payload",
# the run held before tick 0; encrypted they pass on both vendors.) First matching rule wins.
# Every boom's copy too ("*" matches any characters, '/' included): bolter/*/goal is
# bolter/right/goal, never bolter/goal_status.
# The loop-rate streams' view topics (bolter/setpoint/view, ...: common/service/README.md) carry
# the same samples, so they are protected alike.
control_topics="bolter/goal bolter/run_command bolter/run_state bolter/setpoint bolter/setpoint/view bolter/reference* bolter/valve_command bolter/valve_command/view bolter/joint_state*"
control_topics="$control_topics $(on_arm '*' $control_topics | grep '^bolter/\*/' | tr '\n' ' ')"
[ "$bench" = 1 ] && control_topics="$control_topics bench_*"
topic_rule() {  # topic_rule EXPRESSION PROTECTION
  cat <<RULE
        <topic_rule>
          <topic_expression>$1</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>$2</metadata_protection_kind>
          <data_protection_kind>$2</data_protection_kind>
        </topic_rule>
RULE
}
governance() {  # governance CONTROL_PROTECTION DISCOVERY_PROTECTION
  cat <<GOV
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>$2</discovery_protection_kind>
      <liveliness_protection_kind>$2</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
GOV
  for t in $control_topics; do topic_rule "$t" "$1"; done
  topic_rule "*" SIGN
  cat <<GOV
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
GOV
}
governance ENCRYPT ENCRYPT >"$out/governance-encrypt.xml"
governance SIGN SIGN >"$out/governance-sign.xml"
sign "$out" "$out/governance-encrypt.xml"
sign "$out" "$out/governance-sign.xml"
log "governance: governance-encrypt.p7s (control topics encrypted), governance-sign.p7s"

# --- permissions ---------------------------------------------------------------------------
now=$(date -u +%Y-%m-%dT%H:%M:%S)
until=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
topics() { for t in "$@"; do printf '<topic>%s</topic>' "$t"; done; }
# Every grant also allows the transport's private sertype probe topics: the Cyclone backend
# learns a type's sertype from one sample written and read back in-process on
# __bolter_sertype_probe_<pid>_<n> (common/transport/src/cyclone_backend.cpp), and access
# control checks those endpoints like any other. Nothing else uses these topics.
probe_topic="__bolter_sertype_probe_*"
grant() {  # grant ID "PUBLISH TOPICS" "SUBSCRIBE TOPICS"
  # shellcheck disable=SC2086
  cat <<GRANT
    <grant name="$1">
      <subject_name>CN=$1,O=$org,C=$country</subject_name>
      <validity><not_before>$now</not_before><not_after>$until</not_after></validity>
      <allow_rule>
        <domains><id_range><min>$domain_min</min><max>$domain_max</max></id_range></domains>
        <publish><topics>$(topics $2 "$probe_topic")</topics></publish>
        <subscribe><topics>$(topics $3 "$probe_topic")</topics></subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
GRANT
}
permissions() {
  cat <<PERM
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
PERM
  # Every service announces its transport profile and reads every other's
  # (common/service/README.md); the announcement is signed like every topic but not secret.
  profile_topic="bolter/transport_profile"
  # Who may publish what (services/README.md): goals only from the operator, setpoints only
  # from the planner (each stream's view topic, bolter/setpoint/view, by its writer), references only from the shaper, valve commands only from the joint
  # controllers, joint states only from the plant. The emergency stop (from the console) is
  # read by the planner and by the plant, which centres every valve while it is engaged.
  # Parameter changes and authority requests come only from the console; the planner answers
  # the requests on bolter/authority_state (common/planner authority.hpp), the plant emulator
  # its load changes on bolter/plant_status.
  # A boom's processes: the grants below, each topic as ARM's (on_arm). The planner, console,
  # recorder and monitors are the machine's: every boom's topics (every_arm).
  grant_boom() {  # grant_boom PREFIX MAP: a boom's shaper, plant and controllers
    grant "${1}shaper" \
      "$($2 bolter/reference bolter/reference/* bolter/shaper_status bolter/heartbeat $profile_topic)" \
      "$($2 bolter/setpoint bolter/parameter_change $profile_topic)"
    grant "${1}plant_emulator" \
      "$($2 bolter/joint_state bolter/joint_state/* bolter/arm_state bolter/run_state bolter/plant_status bolter/heartbeat $profile_topic)" \
      "$($2 bolter/valve_command bolter/reference bolter/reference/* bolter/run_command bolter/emergency_stop bolter/parameter_change $profile_topic)"
    j=1
    while [ "$j" -le "$controllers" ]; do
      grant "${1}joint_controller.$j" \
        "$($2 bolter/valve_command bolter/valve_command/view bolter/controller_status bolter/controller_status/view bolter/heartbeat $profile_topic)" \
        "$($2 bolter/joint_state bolter/joint_state/$j bolter/reference bolter/reference/$j bolter/parameter_change $profile_topic)"
      j=$((j + 1))
    done
  }
  grant_planner() {  # grant_planner IDENTITY MAP
    grant "$1" \
      "$($2 bolter/setpoint bolter/setpoint/view bolter/goal_status bolter/authority_state bolter/tool_state bolter/heartbeat $profile_topic)" \
      "$($2 bolter/goal bolter/authority_request bolter/joint_state bolter/emergency_stop $profile_topic)"
  }
  same() { printf '%s\n' "$@"; }
  grant_planner planner every_arm
  grant_boom "" same
  for a in $arms; do
    # shellcheck disable=SC2317
    this_arm() { on_arm "$a" "$@"; }
    grant_planner "$a.planner" this_arm
    grant_boom "$a." this_arm
  done
  grant recorder "bolter/heartbeat $profile_topic" "*"
  grant console "$(every_arm bolter/goal bolter/authority_request bolter/emergency_stop bolter/run_event bolter/run_command bolter/parameter_change)" "*"
  for h in $hosts; do grant "monitor.$h" "" "*"; done
  [ "$intruders" = 1 ] && grant intruder "" "*"
  [ "$bench" = 1 ] && grant bench "bench_*" "bench_*"
  cat <<PERM
  </permissions>
</dds>
PERM
}
permissions >"$out/permissions.xml"
sign "$out" "$out/permissions.xml"
log "permissions: $out/permissions.p7s"

# --- what the tests attack with --------------------------------------------------------------
if [ "$intruders" = 1 ]; then
  rogue="$out/rogue"
  mkdir -p "$rogue/identities"
  make_ca "$rogue" "bolter CA"  # same name as ours, different key
  make_identity "$rogue" intruder "$rogue/identities"
  cp "$out/governance-encrypt.xml" "$out/governance-sign.xml" "$rogue/"
  # Forged: the rogue identity may publish everything.
  sed "s|<grant name=\"intruder\">|&|; /<subject_name>CN=intruder/,/<default>/ s|<subscribe>|<publish><topics><topic>*</topic></topics></publish><subscribe>|" \
    "$out/permissions.xml" >"$rogue/permissions.xml"
  for f in governance-encrypt governance-sign permissions; do sign "$rogue" "$rogue/$f.xml"; done
  log "test intruders: identities/intruder (subscribe-only grant), rogue/ (another CA)"
fi
find "$out" \( -name "*.p7s" -o -name "*.xml" -o -name "*_cert.pem" \) -exec chmod 0644 {} +
log "done: $out"
