# System tests: a step on every joint (0.05 to 0.25 m, both directions) from the home pose (unshaped), the step source in the
# planner's place, Cyclone, lockstep as fast as the machine allows.
name: test-step-unshaped
domain: 0
mode: lockstep
vendor: cyclone
params: ../params/no-shaper.yaml
ready_timeout_s: 30
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --initial-pose, home, --record, "{run_dir}/plant.csv"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
  - name: step_source
    service: bolter-step-source
    args: [--initial-pose, home, --amplitude, "0.05,-0.10,0.15,-0.20,0.10,0.25", --step-tick, "2"]
