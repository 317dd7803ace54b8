# Table 1 of the paper as a plant file (bolter-analyze --plant common/plant/presets/table1.yaml).
# Gives the same LinearPlant as the built-in preset `table1`; see ../README.md for the choices
# (annulus area, V_t = stroke x area, Cd = 0.62) and how the result differs from eq. 1.
name: table1
cylinder:
  stroke: 1100 mm
  bore: 80 mm
  rod: 45 mm
  area: annulus
  bulk_modulus: 700 MPa
  mass: 2000 kg
  discharge_coefficient: 0.62
  area_gradient: 18 mm
  valve_pressure_drop: 1.6 MPa
  density: 860 kg/m3
  damping_ratio: 0.4
