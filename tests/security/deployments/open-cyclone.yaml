# tests/security: the whole loop in real time on cyclone DDS WITHOUT security: the control case
# showing that the intruder gets through when nothing stops it.
name: open-cyclone
domain: 0
mode: realtime
vendor: cyclone
params: ../../../deploy/params/joints.yaml
ready_timeout_s: 40
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --record, "{run_dir}/plant.csv"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
  - name: planner
    service: bolter-planner
