# A large 6-DOF synergistic hexapod of the SIMONA Research Simulator class
# (TU Delft). This is a SIMONA-*class* geometry, not the manufacturer's
# drawing: the joint coordinates are a standard 6-6 layout sized from public
# figures and the reasoning below. Do not use it to drive the real SRS.
#
# Frames: x forward, y right, z down. Base frame origin = centroid of the base
# joints (on the floor plane, z = 0); platform frame origin = centroid of the
# upper gimbals. Every number in m, m/s.
#
# Reasoning:
# - Stroke: the SRS hydraulic actuators are reported with a 1.15 m stroke
#   (Advani's kinematic design of the SIMONA motion base, TU Delft, 1998).
#   Here min 2.225 m, max 3.375 m: max - min = 1.15 m, neutral at mid-stroke.
# - Leg speed: about 1 m/s, the order of magnitude quoted for large hydraulic
#   flight-simulator hexapods; leg_speed_max is set to 1.0 m/s.
# - Joint circles: base joints on a 2.0 m radius in three pairs centred at
#   0, 120 and 240 deg, each pair +-8 deg about its centre; upper joints on a
#   1.6 m radius in three pairs centred at 60, 180 and 300 deg, +-12 deg.
#   Radii of 1.5-2.1 m are typical of large (~2-4 m leg) synergistic hexapods.
#   Leg i joins base joint i to the nearest upper joint of the neighbouring
#   pair (the usual crossed 6-6 layout), which gives every leg the same
#   horizontal reach of 1.2874 m.
# - Neutral height: h = sqrt(l0^2 - 1.2874^2) with l0 = 2.80 m (mid-stroke)
#   gives h = 2.4865 m; rounded to 2.49 m (l0 = 2.8031 m, inside the range).
# The loader rejects: joints not 6, centroids away from the origin, coincident
# joints, a singular Jacobian at neutral, min >= max, neutral legs outside the range.
base_joints:        # 6 x [x, y, z], m, base frame
  - [ 1.980536, -0.278346, 0.0]   # 2.0 m at  -8 deg
  - [ 1.980536,  0.278346, 0.0]   # 2.0 m at   8 deg
  - [-0.749213,  1.854368, 0.0]   # 2.0 m at 112 deg
  - [-1.231323,  1.576022, 0.0]   # 2.0 m at 128 deg
  - [-1.231323, -1.576022, 0.0]   # 2.0 m at 232 deg
  - [-0.749213, -1.854368, 0.0]   # 2.0 m at 248 deg
platform_joints:    # 6 x [x, y, z], m, platform frame
  - [ 1.070609, -1.189032, 0.0]   # 1.6 m at -48 deg
  - [ 1.070609,  1.189032, 0.0]   # 1.6 m at  48 deg
  - [ 0.494427,  1.521690, 0.0]   # 1.6 m at  72 deg
  - [-1.565036,  0.332659, 0.0]   # 1.6 m at 168 deg
  - [-1.565036, -0.332659, 0.0]   # 1.6 m at 192 deg
  - [ 0.494427, -1.521690, 0.0]   # 1.6 m at 288 deg
neutral_height: 2.49   # m
leg_length: {min: 2.225, max: 3.375}   # m
leg_speed_max: 1.0     # m/s

limiter:
  knee: 0.8            # soft limiting from 80 % of stroke / of leg_speed_max
engage:
  leg_speed: 0.6       # m/s, peak leg speed of the engage/park ramps (60 % of
                       # leg_speed_max): engage and a park from neutral take ~2.1 s
  min_duration_s: 1.0  # s, per ramp segment; a park from an excursion is two segments
                       # (current -> neutral -> settled), so a signal-triggered park
                       # takes at most ~3.1 s and the host exits well within its 5 s
motion_model:          # off by default: the seed logs the commanded roll
  enabled: false
  bandwidth_hz: 8.0    # hydraulic hexapods: several Hz; an assumption, tune to measurements
  damping: 0.707
  delay_s: 0.03        # s, an assumed command-to-motion transport delay
