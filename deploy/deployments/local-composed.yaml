# The whole system on this host, every process on Cyclone DDS, lockstep paced at real time, with
# the six joint controllers composed into one process (one participant): for a small onboard
# computer (services/joint_controller/README.md, "Composition"). Four processes instead of nine.
#   bolter-launch deploy/deployments/local-composed.yaml --scenario deploy/scenarios/demo.txt --plot demo.png
# {placeholders} are filled in by the launcher (tools/launcher/include/bolter/launcher/deployment.hpp).
name: local-composed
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
    args: [--mode, "{mode}", --pace, "1.0", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --record, "{run_dir}/plant.csv"]
  - name: joint_controllers
    service: bolter-joint-controller
    args: [--joint, "1,2,3,4,5,6", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
  - name: planner
    service: bolter-planner
    args: [--quiet]
  # Every run is recorded: {record_dir} is runs/<name>-<UTC time>/ (bolter-launch --runs-dir,
  # --no-record); bolter-bag info | export | play | check read it.
  - name: recorder
    service: bolter-recorder
    args: [--out, "{record_dir}/run.bag", --deployment, "{deployment}", --meta, "mode={mode}",
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6]
