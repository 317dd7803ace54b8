# Benchmark: the whole loop (plant emulator, six controllers, shaper, planner holding), lockstep as
# fast as the machine allows. Plant cyclone, controllers 1-3 cyclone, 4-6 fast, shaper fast, planner fast.
name: full-mixed
domain: 0
mode: lockstep
vendor: cyclone
params: ../../../deploy/params/joints.yaml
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
    vendor: fast
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
    vendor: fast
  - name: planner
    service: bolter-planner
    vendor: fast
    args: [--quiet]
