# Benchmark: shape-fast with the six controllers composed into one process (one participant,
# --joint 1,2,3,4,5,6), as for a small onboard computer: two processes instead of seven.
# Lockstep as fast as the machine allows.
name: shape-fast-composed
domain: 0
mode: lockstep
vendor: fast
params: ../../../deploy/params/joints.yaml
ready_timeout_s: 30
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --no-observe-references, --expect-readers, "0", --arm-state-every, "100"]
  - name: joint_controllers
    service: bolter-joint-controller
    args: [--joint, "1,2,3,4,5,6", --mode, "{mode}", --reference, hold]
