# deploy/deployments/onboard-mixed.yaml in lockstep as fast as the machine allows: host A on
# Fast DDS, B and C on Cyclone DDS, unsecured (tests/multihost: closed loop across hosts,
# deterministic).
name: onboard-lockstep
domain: 17
mode: lockstep
vendor: cyclone
params: ../../../deploy/params/joints.yaml
transport_profile: ../../../deploy/profiles/default.yaml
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
