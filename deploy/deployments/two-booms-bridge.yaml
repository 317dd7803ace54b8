# Both booms as deploy/deployments/two-booms.yaml (lockstep paced at real time, every process on
# Cyclone DDS, one planner for both, one recorder), with the Foxglove bridge serving both booms'
# topics (bolter-bridge --arms right,left: bolter/right/..., bolter/left/..., and the machine's)
# and the web HMI, whose boom is chosen on the page (http://localhost:8765/?arm=left):
#   bolter-launch deploy/deployments/two-booms-bridge.yaml --duration 600 --no-netns
name: two-booms-bridge
domain: 0
mode: lockstep
vendor: cyclone
params: ../params/joints.yaml
geometry: ../params/boom-geometry.yaml   # both booms' (its `booms:`: the left the right's mirror)
transport_profile: ../profiles/default.yaml
ready_timeout_s: 30
shutdown_timeout_s: 5
# Both booms carry the same cylinders (joints.yaml); each entry may name its own file.
arms:
  - {name: right}
  - {name: left}
processes:
  - name: "{arm}.plant_emulator"
    service: bolter-plant-emulator
    arms: all
    args: [--mode, "{mode}", --pace, "1.0", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --record, "{run_dir}/plant-{arm}.csv"]
  - name: "{arm}.joint_controller.{joint}"
    service: bolter-joint-controller
    arms: all
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: "{arm}.shaper"
    service: bolter-shaper
    arms: all
  # 0.5 m between the links' axes: their half-widths (about 0.15 m each for a bolter's boom
  # and feed, an assumption) and 0.2 m to spare.
  - name: planner
    service: bolter-planner
    args: [--quiet, --arms, "right,left", --geometry, "{geometry}", --clearance, "0.5"]
  - name: recorder
    service: bolter-recorder
    args: [--out, "{record_dir}/run.bag", --deployment, "{deployment}", --geometry, "{geometry}",
           --meta, "mode={mode}",
           --arms, "right,left", --expect, bolter/right/joint_state=1,
           --expect, bolter/left/joint_state=1]
  # Loopback only and no token: every local client may publish goals and emergency stops
  # (services/bridge/README.md, security).
  - name: bridge
    service: bolter-bridge
    args: [--listen, "127.0.0.1:8765", --arms, "right,left"]
