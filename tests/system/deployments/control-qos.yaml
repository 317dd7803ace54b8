# System tests: every hot-path endpoint on the catalogue's own "control" profile (best-effort,
# 3 ms deadline), lockstep on cyclone: one transport profile that the launcher passes to every
# process (--profile), so no process names a QoS itself.
name: test-control-qos
domain: 0
mode: lockstep
vendor: cyclone
params: ../../../deploy/params/joints.yaml
transport_profile: ../../../deploy/profiles/control.yaml
ready_timeout_s: 15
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
    args: [--quiet]
