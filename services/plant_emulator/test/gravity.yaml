# Plant emulator gravity test (gravity_process_test.py): linear eq. 1 joints (preset paper) with
# the load path of a 2000 kg moving mass, held at the shipped `drill` pose by PD controllers,
# under the weight of a mass at the drill bit through the boom's geometry (--geometry).
version: 1
defaults:
  sample_time_s: 0.001
  plant: {model: linear, preset: paper, load: {moving_mass_kg: 2000.0}}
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
  1: {name: boom_lift}
  2: {name: boom_swing}
  3: {name: boom_extend}
  4: {name: drill_tilt}
  5: {name: drill_swing}
  6: {name: drill_feed}
poses:
  drill: [0.80, 0.55, 0.90, 0.40, 0.55, 0.30]
gravity:
  bit_mass_kg: 20.0
