# Half of the processes on each vendor: plant emulator, controllers 1-3 on Cyclone DDS; controllers
# 4-6, shaper and planner on Fast DDS (5 + 5 processes). Lockstep paced at real time.
name: mixed
domain: 0
mode: lockstep
vendor: cyclone
params: ../params/joints.yaml
transport_profile: ../profiles/default.yaml
ready_timeout_s: 20
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    vendor: cyclone
    args: [--mode, "{mode}", --pace, "1.0", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --record, "{run_dir}/plant.csv"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3]
    vendor: cyclone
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
  # Every run is recorded: {record_dir} is runs/<name>-<UTC time>/ (bolter-launch --runs-dir,
  # --no-record); bolter-bag info | export | play | check read it.
  - name: recorder
    service: bolter-recorder
    vendor: cyclone
    args: [--out, "{record_dir}/run.bag", --deployment, "{deployment}", --meta, "mode={mode}",
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6, --ready-delay-ms, "1500"]
