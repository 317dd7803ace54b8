# System test of a bolting plan (bolting_plan_test.py): the whole loop on cyclone, lockstep as
# fast as the machine allows, the planner with the boom's geometry (tool-space goals), recorded
# for `bolter-bag check`. Paths in args are relative to the repository root (the test runs
# there).
name: bolting
domain: 0
mode: lockstep
vendor: cyclone
params: ../../../deploy/params/joints.yaml
ready_timeout_s: 30
shutdown_timeout_s: 5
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
    args: [--quiet, --geometry, deploy/params/boom-geometry.yaml]
  - name: recorder
    service: bolter-recorder
    args: [--out, "{run_dir}/bolting.bag", --deployment, tests/system/deployments/bolting.yaml,
           --meta, "mode={mode}",
           --topics, "bolter/goal,bolter/goal_status,bolter/joint_state,bolter/valve_command,bolter/run_event",
           --dds-config, services/recorder/dds/cyclonedds-recorder.xml,
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6]
