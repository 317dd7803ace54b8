# The whole system on one computer as installed services: `cmake --install` (and the Debian
# package) generate their systemd units from this file with bolter-deploy-gen (bolter.target,
# recordings in /var/lib/bolter). DDS stays on loopback (one host: 127.0.0.1 on lo, unicast
# discovery). bolter-launch runs it like any deployment (in a private network namespace):
#   bolter-launch /usr/share/bolter/deployments/system.yaml --scenario .../scenarios/demo.txt
name: system
domain: 0
mode: realtime
vendor: cyclone
params: ../params/joints.yaml
transport_profile: ../profiles/default.yaml
ready_timeout_s: 20
shutdown_timeout_s: 5
hosts:
  - {name: local, address: 127.0.0.1, interface: lo, console: true}
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    host: local
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --record, "{run_dir}/plant.csv"]
    restart: on-failure
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    host: local
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
    restart: on-failure
  - name: shaper
    service: bolter-shaper
    host: local
    restart: on-failure
  - name: planner
    service: bolter-planner
    host: local
    args: [--quiet]
    restart: on-failure
  - name: recorder
    service: bolter-recorder
    host: local
    args: [--out-dir, "{record_dir}", --meta, "mode={mode}"]
    restart: on-failure
