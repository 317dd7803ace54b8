# One lockstep run on Cyclone DDS recorded twice, into a bag and straight into MCAP
# (bolter-recorder --format mcap, chosen by the .mcap name), so that tests/mcap compares the
# two files sample by sample. Both store this deployment (repository-relative, as the launcher
# runs from the root in the tests) and the parameter file, so that `bolter-bag check` replays
# either.
name: record-bag-and-mcap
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
    joints: [1, 2, 3]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
  - name: planner
    service: bolter-planner
    args: [--quiet]
  - name: recorder_bag
    service: bolter-recorder
    args: [--out, "{run_dir}/run.bag", --name, recorder_bag, --meta, "mode={mode}",
           --deployment, tests/mcap/deployments/record-both.yaml,
           --topics, "bolter/goal,bolter/goal_status,bolter/joint_state,bolter/valve_command",
           --dds-config, services/recorder/dds/cyclonedds-recorder.xml,
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6]
  - name: recorder_mcap
    service: bolter-recorder
    args: [--out, "{run_dir}/run.mcap", --name, recorder_mcap, --meta, "mode={mode}",
           --deployment, tests/mcap/deployments/record-both.yaml,
           --topics, "bolter/goal,bolter/goal_status,bolter/joint_state,bolter/valve_command",
           --dds-config, services/recorder/dds/cyclonedds-recorder.xml,
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6]
