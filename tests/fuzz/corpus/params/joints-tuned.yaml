# Like joints.yaml, but the FO-PD gains are designed by the tuner at configure time from a
# specification (the paper's sec. 3 method: phase margin at the gain crossover, flat phase there,
# |L| = 1), instead of being written here. Units are in the key names (see joints.yaml).
version: 1

defaults:
  sample_time_s: 0.001
  plant: {model: linear, preset: paper}
  controller:
    type: fopd
    tuning:
      wcg_rad_s: 12.0             # gain crossover frequency, rad/s
      phase_margin_deg: 70.0      # phase margin at the crossover, degrees
  shaper: {type: zvd, design: auto}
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
  home: [0.10, 0.55, 0.10, 0.55, 0.55, 0.10]
  mid:  [0.55, 0.55, 0.55, 0.55, 0.55, 0.55]
