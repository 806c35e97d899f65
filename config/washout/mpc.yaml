# Model-predictive motion cueing for config/platform/simona.yaml: the
# platform's motion planned over 1 s (10 control steps of 0.1 s, the cost
# evaluated every tick) to minimise the perceived-motion error, simulator
# against aircraft, inside the platform's limits. The model, cost and
# constraints: include/cybercue/mpc/mpc.h and docs/cueing-mpc.md. SI units.
type: mpc
platform: ../platform/simona.yaml
perception: ../perception/telban-cardullo-2005.yaml   # canals and otoliths of the cost
pilot_reference_point: {cabin: [0, 0, -1]}   # m, the pilot's head from the platform origin (z down), as classical.yaml
horizon: {steps: 10, step_s: 0.1}     # N control steps of step_s (s)
reference: {mode: held}               # the aircraft input held over the horizon
weights:
  # per (m/s^2)^2 s, (rad/s)^2 s: each axis weighted by 1/threshold^2 of the
  # perception file (0.06, 0.06, 0.15 m/s^2; 2.0, 2.0, 1.6 deg/s), scaled so fx is 1:
  # the cost's error is the "combined" error of docs/cueing-mpc.md
  perceived: {fx: 1.0, fy: 1.0, fz: 0.16, p: 2.95, q: 2.95, r: 4.61}
  position: {x: 0.5, y: 0.5, z: 0.5, roll: 0.5, pitch: 0.5, yaw: 0.5}  # per m^2 s, rad^2 s
  velocity: {x: 0.1, y: 0.1, z: 0.1, roll: 0.1, pitch: 0.1, yaw: 0.1}  # per (m/s)^2 s
  input: {x: 1.0e-3, y: 1.0e-3, z: 1.0e-3, roll: 1.0e-3, pitch: 1.0e-3, yaw: 1.0e-3, roll_t: 1.0e-3, pitch_t: 1.0e-3}
  input_rate: {x: 1.0e-4, y: 1.0e-4, z: 1.0e-4, roll: 1.0e-4, pitch: 1.0e-4, yaw: 1.0e-4, roll_t: 1.0e-4, pitch_t: 1.0e-4}
limits:
  # m, rad; x, y 0.3 and yaw 0.2 (not 0.4): a lower combined error on every
  # motion of the comparison's set (docs/cueing-mpc.md)
  position: {x: 0.3, y: 0.3, z: 0.3, roll: 0.3, pitch: 0.3, yaw: 0.2}
  velocity: {x: 0.8, y: 0.8, z: 0.6, roll: 0.5, pitch: 0.5, yaw: 0.5}       # m/s, rad/s
  acceleration: {x: 5.0, y: 5.0, z: 5.0, roll: 3.0, pitch: 3.0, yaw: 3.0, roll_t: 0.5, pitch_t: 0.5}
  tilt_angle: 0.3        # rad, the tilt DOFs' angle
  # tilt_rate (rad/s): must be below the perception file's rotation threshold
  # (the lower of roll and pitch, 2.0 deg/s here); without the key it is 0.8
  # times it, 0.0279 rad/s (1.6 deg/s), so the tilt is not felt as rotation.
  leg_margin: 0.12       # m: the limiter's knee starts at 80 % of the 0.575 m half-stroke
                         # (0.115 m from each end); it also covers the linearisation at neutral
  leg_speed_margin: 0.25 # m/s: below the limiter's speed knee (80 % of leg_speed_max)
solver: {max_iter: 40, eps_abs: 1.0e-5, fault_ticks: 50}
