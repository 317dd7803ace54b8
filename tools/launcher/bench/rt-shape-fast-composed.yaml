# Benchmark: rt-shape-fast with the six controllers composed into one process (one participant,
# --joint 1,2,3,4,5,6): two processes instead of seven. Real time at 1 kHz (the wall clock), the
# first second left out of the figures.
name: rt-shape-fast-composed
domain: 0
mode: realtime
vendor: fast
params: ../../../deploy/params/joints.yaml
ready_timeout_s: 30
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --no-observe-references, --expect-readers, "0", --arm-state-every, "100",
           --warmup-ticks, "1000"]
  - name: joint_controllers
    service: bolter-joint-controller
    args: [--joint, "1,2,3,4,5,6", --mode, "{mode}", --reference, hold]
