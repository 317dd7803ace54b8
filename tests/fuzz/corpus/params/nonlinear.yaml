# System tests: every joint is the nonlinear cylinder of the paper's Table 1 (the plant emulator's
# "physical preset"), with FO-PD gains designed by the tuner on its linearisation.
version: 1
defaults:
  sample_time_s: 0.001
  plant: {model: nonlinear, preset: table1}
  controller:
    type: fopd
    tuning: {wcg_rad_s: 30.0, phase_margin_deg: 75.0}
    output_limits: {min: -1.0, max: 1.0}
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
