# System tests: half of the processes on each vendor (emulator, controllers 1-3: Cyclone;
# controllers 4-6, shaper, planner: Fast), lockstep as fast as the machine allows.
name: test-mixed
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
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3]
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
