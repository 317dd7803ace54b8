# Golden run on both vendors (plant and controllers 1-3 on Cyclone, the rest on Fast DDS), lockstep, unpaced, recorded by
# bolter-recorder (goals, goal status, joint states, valve commands). Regenerate the recording
# with tests/recorder/regenerate-golden.sh (run from the repository root: the recorder stores
# this file by its path relative to there).
name: golden-mixed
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
    vendor: fast
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
    vendor: fast
  - name: planner
    service: bolter-planner
    vendor: fast
    args: [--quiet]
  - name: recorder
    service: bolter-recorder
    args: [--out, "{run_dir}/golden.bag", --deployment, tests/recorder/deployments/golden-mixed.yaml,
           --meta, "mode={mode}", --meta, "scenario=tests/recorder/scenarios/golden.txt",
           --topics, "bolter/goal,bolter/goal_status,bolter/joint_state,bolter/valve_command",
           --dds-config, services/recorder/dds/cyclonedds-recorder.xml,
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6, --ready-delay-ms, "1500"]
