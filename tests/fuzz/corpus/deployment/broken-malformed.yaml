# System tests: a malformed deployment (an unknown key in a process entry).
name: broken
processes:
  - name: plant_emulator
    service: bolter-plant-emulator
    argz: [--mode, lockstep]
