# A lockstep run paced at real time (so that an operator's console can switch a joint's
# feed-forward and step a joint's load while it runs), recorded with the parameter changes and the
# services' answers (the plant emulator's on bolter/plant_status): the recording
# feedforward_load_replay_test.cpp checks with `bolter-bag check`. Paths are relative to the
# repository root; the test makes them absolute and gives joint 1 a moving mass (its load path).
name: ffload
domain: 0
mode: lockstep
vendor: cyclone
params: ../../../deploy/params/joints.yaml
ready_timeout_s: 30
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}", --pace, "1.0"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
  - name: planner
    service: bolter-planner
    args: [--quiet]
  - name: recorder
    service: bolter-recorder
    args: [--out, "{run_dir}/ffload.bag", --deployment, tests/recorder/deployments/ffload.yaml,
           --meta, "mode={mode}",
           --topics, "bolter/goal,bolter/goal_status,bolter/joint_state,bolter/valve_command,bolter/parameter_change,bolter/controller_status,bolter/shaper_status,bolter/plant_status",
           --dds-config, services/recorder/dds/cyclonedds-recorder.xml,
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6]
