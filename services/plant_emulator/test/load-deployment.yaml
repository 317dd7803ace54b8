# Plant emulator load test: the emulator with plant.load (load.yaml), the six controllers, the
# shaper and the step source holding the home pose (amplitude 0), lockstep as fast as possible.
name: test-plant-load
domain: 0
mode: lockstep
vendor: cyclone
params: load.yaml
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
    args: [--initial-pose, home, --amplitude, "0.0", --step-tick, "2"]
