# The machine's three onboard computers on one network (deploy/README.md), secured:
#   A  operator side: planner and shaper; the operator console connects here
#   B  joint controllers 1-6, next to the valves
#   C  plant I/O: the plant emulator here
# Real time at 1 kHz. Discovery is unicast to the three addresses (no multicast);
# `bolter-launch onboard.yaml --host B` starts B's share, bolter-deploy-gen writes each
# computer's bundle (systemd units, DDS files, its own identities). tests/multihost runs exactly
# this file across network namespaces (each computer's interface is called eth0 there too).
# DDS Security on every participant (tools/security/README.md): authenticated by the bolter CA,
# permissions say who may publish what (valve commands only the joint controllers, setpoints
# only the planner), control topics encrypted (a listener on the network reads neither
# commands nor states; signing alone would keep them readable on the wire). One vendor
# everywhere, Cyclone DDS: a secured Fast DDS 2.9.1 <-> Cyclone 0.10.2 handshake fails whenever
# the Fast participant has the lower GUID, so the mixed-vendor variant runs unsecured
# (onboard-mixed.yaml). The PKI path is where a host's bundle installs its files.
name: onboard
domain: 17
mode: realtime
vendor: cyclone
params: ../params/joints.yaml
transport_profile: ../profiles/default.yaml
ready_timeout_s: 40
shutdown_timeout_s: 5
security: {pki: /opt/bolter/etc/pki, protection: encrypt}
hosts:
  - {name: A, address: 10.77.0.1, interface: eth0, vendor: cyclone, console: true}
  - {name: B, address: 10.77.0.2, interface: eth0, vendor: cyclone}
  - {name: C, address: 10.77.0.3, interface: eth0, vendor: cyclone}
processes:
  - name: planner
    service: bolter-planner
    host: A
    args: [--quiet]
    restart: on-failure
  - name: shaper
    service: bolter-shaper
    host: A
    restart: on-failure
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    host: B
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
    restart: on-failure
  - name: plant_emulator
    service: bolter-plant-emulator
    host: C
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --record, "{run_dir}/plant.csv"]
    restart: on-failure
  # Every run recorded on C, beside the plant: a new run-<UTC>.bag in {record_dir} on every
  # start (bolter-launch: runs/onboard-<UTC>/; systemd: the state directory /var/lib/bolter), so
  # a recorder restarted by its policy never replaces the recording it was making. What the
  # machine did: goals, states, valve commands, statuses; not the planner's setpoints and the
  # shaper's references between them (half the samples; each one decrypted costs C's CPU).
  - name: recorder
    service: bolter-recorder
    host: C
    args: [--out-dir, "{record_dir}", --meta, "mode={mode}",
           --exclude, "bolter/setpoint,bolter/reference",
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6]
    restart: on-failure
