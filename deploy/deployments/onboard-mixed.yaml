# UNSECURED alternative to onboard.yaml (deploy/README.md): the same three computers with
# host A (planner, shaper, console) on Fast DDS and B, C on Cyclone DDS. It runs without DDS
# Security because a secured Fast DDS 2.9.1 <-> Cyclone DDS 0.10.2 handshake completes only when
# the Cyclone participant has the lower GUID (tools/security/README.md), which fails for most
# of this split's pairs. Anyone who can send to the onboard network can then read every topic
# and write goals and valve commands (tests/multihost onboard_intruder shows both): use it only
# on a network nothing else can reach, e.g. to run the operator side on Fast DDS.
name: onboard-mixed
domain: 17
mode: realtime
vendor: cyclone
params: ../params/joints.yaml
transport_profile: ../profiles/default.yaml
ready_timeout_s: 30
shutdown_timeout_s: 5
hosts:
  - {name: A, address: 10.77.0.1, interface: eth0, vendor: fast, console: true}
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
