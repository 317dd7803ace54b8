# System tests: the six joint controllers composed into one process on one Fast DDS participant
# (--joint 1,2,3,4,5,6); the emulator, shaper and planner on Cyclone. Lockstep as fast as the
# machine allows.
name: test-composed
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
           --record, "{run_dir}/plant.csv"]
  - name: joint_controllers
    service: bolter-joint-controller
    vendor: fast
    args: [--joint, "1,2,3,4,5,6", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
  - name: planner
    service: bolter-planner
    args: [--quiet]
