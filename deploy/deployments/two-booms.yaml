# The machine's two booms on this host, every process on Cyclone DDS, lockstep paced at real
# time: per boom a plant emulator, six joint controllers and a shaper, each started with
# --arm ARM (their per-arm topics are bolter/ARM/...: common/transport/README.md); one planner
# for both booms, so that it decides every goal knowing both booms' planned paths and refuses
# one that would bring them closer than the clearance; one recorder for both.
#   bolter-launch deploy/deployments/two-booms.yaml --scenario deploy/scenarios/two-booms.txt
name: two-booms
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
