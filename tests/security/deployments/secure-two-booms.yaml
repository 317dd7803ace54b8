# tests/security: the machine's two booms on Cyclone DDS with DDS Security (control topics
# encrypted), lockstep paced at real time; the PKI (bolter-pki.sh --arms "right left") comes
# from bolter-launch --pki. Each boom's processes have their boom's identities
# ("{arm}.<service>"), granted that boom's topics only; one planner for both.
name: secure-two-booms
domain: 0
mode: lockstep
vendor: cyclone
params: ../../../deploy/params/joints.yaml
ready_timeout_s: 60
shutdown_timeout_s: 20
security: {protection: encrypt}
arms:
  - {name: right}
  - {name: left}
processes:
  - name: "{arm}.plant_emulator"
    service: bolter-plant-emulator
    arms: all
    args: [--mode, "{mode}", --pace, "1.0", --ticks, "{ticks}", --breakpoints, "{breakpoints}"]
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
    args: [--arms, "right,left"]
