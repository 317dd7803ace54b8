# Plant emulator gravity test (gravity_process_test.py): the emulator with the boom's geometry
# and gravity.bit_mass_kg of gravity.yaml, the six controllers, the shaper and the step source
# holding the drill pose (amplitude 0), lockstep paced at real time (so that a console can change
# the bit's mass while it runs). Run from the source tree (the geometry path is relative to it).
name: test-plant-gravity
domain: 0
mode: lockstep
vendor: cyclone
params: gravity.yaml
ready_timeout_s: 30
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --initial-pose, drill, --geometry, deploy/params/boom-geometry.yaml, --pace, "1.0",
           --record, "{run_dir}/plant.csv"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
  - name: step_source
    service: bolter-step-source
    args: [--initial-pose, drill, --amplitude, "0.0", --step-tick, "2"]
