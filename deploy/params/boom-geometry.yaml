# Kinematic geometry of the bolter's boom (bolter::kinematics, see common/kinematics/README.md).
# A typical two-boom roof bolter in a roadway 5 m wide and 3.5 m high. The file describes one boom
# (the one the six joints of joints.yaml drive) as the RIGHT boom; `booms:` at the end places the
# machine's booms, the left one the right's mirror image in the plane y = 0. Lengths in metres,
# angles in degrees.
#
# Machine frame: origin on the floor on the carrier's centreline, below the front edge of its
# deck; x forward (towards the face), y left, z up. Roadway: ribs at y = +-2.5 m, roof at z = 3.5 m
# (source: the requirement's roadway). Each dimension says where it comes from; "assumption"
# means a plausible value chosen for this layout, not taken from a manufacturer's drawing.
#
# Chain: swing pivot --boom_swing about z--> lift pivot --boom_lift (elevation)--> boom along its
# axis (length_m + boom_extend) --drill_tilt about the boom tip's transverse axis, then
# drill_swing about the tilted boom axis--> feed frame; the bit sits at bit_offset_m + drill_feed
# along the feed axis (z of the feed frame), which is the feed direction.
#
# Joint mapping (joints.yaml names, by mechanism): boom_lift = boom lift, boom_swing = boom swing,
# boom_extend = telescopic extension, drill_tilt = feed dump/tilt, drill_swing = feed swing,
# drill_feed = feed. The names match joints.yaml's joints 1..6 one to one.
#
# Every joint is the same cylinder (joints.yaml, from the paper's Table 1: 1100 mm stroke, 80/45 mm
# bore/rod), so every triangle below is sized for a 1.1 m stroke; the wrist triangles are larger
# than a real bolter's, whose tilt and swing cylinders are shorter.
version: 1
description: typical two-boom roof bolter, right boom, 5 m x 3.5 m roadway

base:
  swing_pivot_m: [0.30, -1.00, 1.20]   # assumption: boom bracket 0.3 m ahead of the deck edge,
                                       # 1.0 m right of the centreline (half the 2 m between two
                                       # booms), 1.2 m above the floor (deck height of a low carrier)
  lift_pivot_m: [0.25, 0.0, 0.15]      # assumption: lift hinge 0.25 m ahead of and 0.15 m above
                                       # the swing axis, on the swing bracket

boom:
  length_m: 1.60   # assumption: lift hinge to boom tip with the telescope retracted; 1.6 m to
                   # 2.7 m with the 1.1 m telescope stroke reaches 1.6 m to 3.2 m ahead of the deck

feed:
  bit_offset_m: [0.0, 0.0, 0.30]   # assumption: bit 0.3 m along the feed axis from the boom-tip
                                   # cardan with the feed retracted (no side offset)
  positioning_extension_m: 0.02    # the feed held at its retracted limit (joints.yaml) while
                                   # positioning; the IK's default for the redundant joint

# Revolute joints: base_arm_m = pivot to the cylinder's base pin, rod_arm_m = pivot to its rod-end
# pin, closed_length_m = pin-to-pin length at zero extension; the angle at the pivot follows from
# the triangle law. reference: the joint angle at one rod extension; direction: +1 when the joint
# angle grows as the rod extends.
joints:
  boom_lift:
    base_arm_m: 1.70       # assumption
    rod_arm_m: 1.50        # assumption
    closed_length_m: 1.45  # assumption: the 1.1 m stroke plus 0.35 m of head, gland and pins
    stroke_m: 1.10         # joints.yaml / Table 1
    direction: 1           # extending lifts the boom
    reference: {extension_m: 0.02, angle_deg: -5.0}   # assumption: 5 deg below horizontal at the
                                                      # retracted limit; 45 deg at the extended
  boom_swing:
    base_arm_m: 1.20       # assumption
    rod_arm_m: 1.50        # assumption
    closed_length_m: 1.45  # assumption (as boom_lift)
    stroke_m: 1.10         # joints.yaml / Table 1
    direction: -1          # extending swings the boom to the right (towards the right rib)
    reference: {extension_m: 0.55, angle_deg: 0.0}    # straight ahead at mid stroke (joints.yaml's
                                                      # poses hold 0.55); +30 / -44 deg at the limits
  boom_extend:
    stroke_m: 1.10         # joints.yaml / Table 1; the rod extension is the telescope's extension
  drill_tilt:
    base_arm_m: 0.90       # assumption
    rod_arm_m: 1.70        # assumption
    closed_length_m: 1.45  # assumption (as boom_lift)
    stroke_m: 1.10         # joints.yaml / Table 1
    direction: 1           # extending dumps the feed forward (towards +x of the boom)
    reference: {extension_m: 0.40, angle_deg: 29.87}  # joints.yaml's `drill` pose (lift 0.80,
                                                      # tilt 0.40) holds the feed vertical: the
                                                      # lift angle at 0.80 m is 29.87 deg
  drill_swing:
    base_arm_m: 1.60       # assumption
    rod_arm_m: 1.40        # assumption
    closed_length_m: 1.45  # assumption (as boom_lift)
    stroke_m: 1.10         # joints.yaml / Table 1
    direction: 1           # extending leans the feed top towards the right rib
    reference: {extension_m: 0.55, angle_deg: 0.0}    # square to the boom at mid stroke;
                                                      # -25 / +31.5 deg at the limits
  drill_feed:
    stroke_m: 1.10         # joints.yaml / Table 1; the rod extension is the bit's travel (1:1)

# The machine's booms, by the names their arms run under (a deployment's `arms`, a plan's `boom`,
# the planner's --arms): each a copy of the boom above, `mirror: true` reflected in y = 0, and
# `swing_pivot_m: [x, y, z]` (machine frame) if its bracket sits elsewhere than that (mirrored)
# boom's. A one-boom deployment (no arm names) runs the first.
booms:
  right: {}              # the boom described above
  left: {mirror: true}   # assumption: the two booms' brackets symmetric about the centreline
