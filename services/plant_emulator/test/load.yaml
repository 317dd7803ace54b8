# Plant emulator load test (load-deployment.yaml): linear eq. 1 joints (preset paper) held at the
# home pose by PD controllers, joint 1 against a constant force, joint 2 against a step of it.
version: 1
defaults:
  sample_time_s: 0.001
  plant: {model: linear, preset: paper}
  controller:
    type: pd
    gains: {kp: 0.2, kd: 0.02}
    output_limits: {min: -1.0, max: 1.0}
  shaper: {type: none}
  limits:
    position_min_m: 0.02
    position_max_m: 1.08
    velocity_max_m_s: 0.25
    acceleration_max_m_s2: 1.0
    stop_deceleration_m_s2: 2.0
joints:
  1:
    name: constant_load
    plant: {load: {force_n: 1500.0, moving_mass_kg: 2000.0}}
  2:
    name: step_load
    plant: {load: {step_time_s: 0.4995, step_force_n: -1000.0, moving_mass_kg: 2000.0}}
  3: {name: unloaded}
  4: {name: j4}
  5: {name: j5}
  6: {name: j6}
poses:
  home: [0.50, 0.50, 0.50, 0.50, 0.50, 0.50]
