# Benchmark (services/bridge/bench): the whole loop (plant emulator, six controllers, shaper,
# planner holding) at 1 kHz on the wall clock, every process on Cyclone DDS, and bolter-bridge
# (its clients: bridge_bench.py).
name: rt-full-cyclone-bridge
domain: 0
mode: realtime
vendor: cyclone
params: ../../../deploy/params/joints.yaml
transport_profile: ../../../deploy/profiles/default.yaml
ready_timeout_s: 30
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --arm-state-every, "100"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3]
    vendor: cyclone
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [4, 5, 6]
    vendor: cyclone
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
    vendor: cyclone
  - name: planner
    service: bolter-planner
    vendor: cyclone
    args: [--quiet]
  - name: bridge
    service: bolter-bridge
    vendor: cyclone
    args: [--listen, "127.0.0.1:8765"]
