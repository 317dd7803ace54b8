# Both booms drilling their halves of the roof in one lockstep run, as fast as the loop goes
# (tests/system/two_booms_bolting_test.py): deploy/deployments/two-booms.yaml without its real-time
# pace, recording every topic of both booms.
name: two-booms-bolting
domain: 0
mode: lockstep
vendor: cyclone
params: ../../../deploy/params/joints.yaml
geometry: ../../../deploy/params/boom-geometry.yaml   # both booms' (its `booms:`)
transport_profile: ../../../deploy/profiles/default.yaml
ready_timeout_s: 30
shutdown_timeout_s: 5
arms:
  - {name: right}
  - {name: left}
processes:
  - name: "{arm}.plant_emulator"
    service: bolter-plant-emulator
    arms: all
    args: [--mode, "{mode}", --ticks, "{ticks}", --breakpoints, "{breakpoints}",
           --record, "{run_dir}/plant-{arm}.csv"]
  - name: "{arm}.joint_controller.{joint}"
    service: bolter-joint-controller
    arms: all
    joints: [1, 2, 3, 4, 5, 6]
    args: [--joint, "{joint}", --mode, "{mode}"]
  - name: "{arm}.shaper"
    service: bolter-shaper
    arms: all
  - name: planner
    service: bolter-planner
    args: [--quiet, --arms, "right,left", --geometry, "{geometry}", --clearance, "0.5"]
  - name: recorder
    service: bolter-recorder
    args: [--out, "{run_dir}/run.bag", --deployment, "{deployment}", --geometry, "{geometry}",
           --meta, "mode={mode}",
           --arms, "right,left", --expect, bolter/right/joint_state=1,
           --expect, bolter/left/joint_state=1]
