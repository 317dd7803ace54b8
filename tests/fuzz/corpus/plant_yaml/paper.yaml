# Eq. 1 exactly as printed (last line): 45.1 / (s (s^2/436.81 + 0.04 s + 1)).
name: paper
coefficients:
  k: 45.1
  a2: 0.002289324878093450  # 1/436.81
  a1: 0.04
