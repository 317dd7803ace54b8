# Benchmark: the floors' shape (lockstep-floofast as the machine allows.
name: shape-mixed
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
           --no-observe-references, --expect-readers, "0", --arm-state-every, "100"]
? - name: joint_controller.{joint}
    service: bolter-joint-contller
    joints: [1, 2, 3]
    vendor: cyclone
    args: [--joint, "{joint}", --mode, "{mode}", --reference, hold]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [4, 5, 6]
    vendor: fast
    args: [--joint, "{joint}", --mode, "{mode}", --reference, hold]
