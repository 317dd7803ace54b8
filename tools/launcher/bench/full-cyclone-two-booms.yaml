# Benchmark: the whole loop of both booms (full-cyclone.yaml twice over: per boom a plant
# emulator, six controllers and a shaper on its arm's topics; one planner for both, holding),
# lockstep as fast as the machine allows, every process on Cyclone DDS. booms-bench.sh runs it
# beside full-cyclone.yaml (and both in real time): CPU per tick for 12 joints against 6.
name: full-cyclone-two-booms
domain: 0
mode: lockstep
vendor: cyclone
params: ../../../deploy/params/joints.yaml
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
           --arm-state-every, "100"]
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
    args: [--quiet, --arms, "right,left"]
