# The whole system in real time (1 kHz wall clock; latest command held, late/missing counted),
# every process on Cyclone DDS, with the Foxglove bridge (services/bridge): open
# ws://localhost:8765 in Foxglove while it runs
#   bolter-launch deploy/deployments/local-bridge.yaml --duration 600 --no-netns
# (the default private namespace keeps the bridge's port inside it: join it with --netns NAME
# and `bolter-launch attach NAME -- CMD`).
name: local-bridge
domain: 0
mode: realtime
vendor: cyclone
params: ../params/joints.yaml
geometry: ../params/boom-geometry.yaml   # the boom's: the bit's pose (bolter/tool_state), drill-at
transport_profile: ../profiles/default.yaml
ready_timeout_s: 20
shutdown_timeout_s: 5
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --record, "{run_dir}/plant.csv"]
  - name: joint_controller.{joint}
    service: bolter-joint-controller
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: shaper
    service: bolter-shaper
  - name: planner
    service: bolter-planner
    args: [--quiet, --geometry, "{geometry}"]
  # Every run is recorded: {record_dir} is runs/<name>-<UTC time>/ (bolter-launch --runs-dir,
  # --no-record); bolter-bag info | export | play | check read it.
  - name: recorder
    service: bolter-recorder
    args: [--out, "{record_dir}/run.bag", --deployment, "{deployment}", --geometry, "{geometry}",
           --meta, "mode={mode}",
           --expect, bolter/joint_state=1, --expect, bolter/valve_command=6]
  # Loopback only and no token: every local client may publish goals and emergency stops
  # (services/bridge/README.md, security).
  - name: bridge
    service: bolter-bridge
    args: [--listen, "127.0.0.1:8765"]
