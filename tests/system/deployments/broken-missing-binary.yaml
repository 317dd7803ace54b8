# System tests: a deployment naming a service binary that does not exist.
name: broken
params: ../../../deploy/params/joints.yaml
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
  - name: ghost
    service: bolter-ghost-service
