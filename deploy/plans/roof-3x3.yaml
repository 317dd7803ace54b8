# Bolting plan: a 3 x 3 roof pattern drilled by the right boom from one set-up (format:
# common/bolting/README.md). Lengths in metres, angles in degrees.
#
# Roadway frame: origin on the floor on the roadway's centreline at station 0, x along the
# roadway towards the face, y across (left positive), z up. Machine frame: as
# deploy/params/boom-geometry.yaml (x forward, y left, z up, origin on the floor below the
# front edge of the deck, on the carrier's centreline).
version: 1
description: 3 x 3 roof pattern, right half of a 5 m x 3.5 m roadway, one set-up
boom: right            # boom-geometry.yaml's right boom

roadway:
  width_m: 5.0         # the requirement's roadway: 5 m wide,
  height_m: 3.5        # 3.5 m high (the roof plane the collars lie on)

machine:               # the machine's origin in roadway coordinates, and its heading
  along_m: 0.0         # assumption: the carrier trammed up to station 0,
  across_m: 0.0        # on the roadway's centreline,
  heading_deg: 0.0     # square to the face

drilling:
  standoff_m: 0.50     # assumption: the bit held 0.5 m short of the collar while the operator
                       # checks the position: with the feed retracted the shipped boom reaches
                       # z = 3.0 m over the whole pattern but 3.4 m only in a narrow band
                       # (common/kinematics README), so the feed's stroke closes the gap
  depth_m: 0.40        # assumption: the feed travels standoff + depth = 0.9 m of its 1.06 m
                       # (joints.yaml); a real bolt hole is 1.5-2.4 m, drilled with a longer
                       # feed and rod changes

pattern:
  rows:                # rows across the roadway, drilled in order
    count: 3
    first_along_m: 1.95  # assumption: inside the boom's reach at the standoff height (z = 3.0 m:
                         # x = 1.9 ... 2.7 m over the right half, IK-probed on boom-geometry.yaml)
    spacing_m: 0.35      # assumption: three rows from one set-up within that reach (1.95, 2.30,
                         # 2.65 m); roof-control plans usually space bolts 1.0-1.5 m, which this
                         # boom covers by tramming between set-ups
  across:              # holes of each row, from the right rib towards the centreline
    count: 3
    first_m: -2.00     # assumption: the rib-side hole 0.5 m from the right rib (y = -2.5 m)
    spacing_m: 0.75    # assumption: -2.0, -1.25, -0.5 m: the right boom's half of the roof
  angle_to_roof_deg: 90  # square to the roof (the feed vertical)
  rib_holes:           # each row's hole nearest the right rib leans towards the rib
    side: right
    angle_to_roof_deg: 75  # assumption: the rib-side bolt angled 15 deg over the rib
