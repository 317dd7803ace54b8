# tools/security/bench.sh: the whole loop (9 processes) on fast DDS in lockstep as fast as the
# machine allows, with DDS Security (control topics encrypted, PKI from --pki).
name: bench-full-fast-secure
domain: 0
mode: lockstep
vendor: fast
params: ../../../deploy/params/joints.yaml
ready_timeout_s: 40
shutdown_timeout_s: 5
security: {protection: encrypt}
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
  - name: planner
    service: bolter-planner
    args: [--quiet]
