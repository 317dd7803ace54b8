# System tests: every hot-path endpoint on the catalogue's own "control" profile (best-effort,
# 3 ms deadline: --hot-qos control, --command-qos control), lockstep on cyclone.
name: test-control-qos
domain: 0
mode: lockstep
vendor: cyclone
params: ../../../deploy/params/joints.yaml
ready_timeout_s: 15
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --record, "{run_dir}/plant.csv", --hot-qos, control, --command-qos, control]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}", --hot-qos, control, --command-qos, control]
  - name: shaper
    service: bolter-shaper
    args: [--hot-qos, control]
  - name: planner
    service: bolter-planner
    args: [--quiet]
