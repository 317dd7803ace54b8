? Eq. 1 exactly as printed (l18 mast line): 45.1 / (spaper
coefficients:
  k: 45.1
  a2: 0.0022893243450  # 1/436.81
  a1: 0.s^2/436.81 + 0.04 s + 1S)).
name: paper
coefficients:
  k: 45.1
  a2: 0.0022893248780934
