# OMCT-style frequency-response tests of the complete cueing chain
# (cueing/omct.h; docs/cueing-design.md). What each number rests on:
#
# CONFIRMED from public descriptions of the Objective Motion Cueing Test of
# ICAO Doc 9625 (3rd ed. 2009, 4th ed. 2015): Hosman & Advani, "Design and
# evaluation of the objective motion cueing test and criterion", The
# Aeronautical Journal 120 (2016); Seehof, Durak & Duda, "Objective Motion
# Cueing Test - Experiences of a New User", AIAA MST 2014:
#   - the test measures the complete motion-cueing system (algorithm,
#     actuator transformation, platform) from the aircraft's specific force
#     and angular rate to the simulator's, at the pilot reference point;
#   - there are 10 tests: pitch, roll, yaw (rotational); surge, sway, heave
#     (translational); and the cross-couplings pitch -> surge, roll -> sway
#     (the false specific force of a rotation) and surge -> pitch,
#     sway -> roll (the tilt coordination);
#   - 12 frequencies, logarithmically spaced, from 0.1 to 15.85 rad/s: here
#     10^(k/5) rad/s, k = -5..6.
# NOT CONFIRMED here (the standard's tables could not be consulted), so
# ASSUMED and chosen by us:
#   - the input amplitudes: the standard prescribes amplitudes per frequency;
#     these are one amplitude per test, chosen to keep the shipped
#     platform (config/platform/simona.yaml) and the classical chain's
#     3 deg/s tilt rate limit out of their limits: 0.2 m/s^2 for specific
#     force, 5 deg/s (0.0872665 rad/s) for angular rate. A point where a limit
#     acted anyway is marked limited in the results.
#   - the outputs of the cross-coupling tests: pitch -> surge and roll -> sway
#     measure the simulator's specific force per unit aircraft rate
#     ((m/s^2)/(rad/s)); surge -> pitch and sway -> roll the simulator's rate
#     per unit aircraft specific force ((rad/s)/(m/s^2)).
#   - the rotational tests drive the angular rate (the aircraft attitude and
#     angular acceleration move with it); the translational tests drive
#     specific force alone.
#   - settle_s and window_s (how long to discard and to measure): ours.
frequencies: [0.1, 0.158489, 0.251189, 0.398107, 0.630957, 1.0,
              1.584893, 2.511886, 3.981072, 6.309573, 10.0, 15.848932]   # rad/s
settle_s: 30.0   # s: the classical chain's slowest pole (0.25 rad/s) decays e^-7.5
window_s: 5.0    # s, at least one whole cycle
tests:
  - {name: pitch, input: q, output: q_sim, cross: [f_x_sim], amplitude: 0.0872665}
  - {name: roll, input: p, output: p_sim, cross: [f_y_sim], amplitude: 0.0872665}
  - {name: yaw, input: r, output: r_sim, amplitude: 0.0872665}
  - {name: surge, input: fx, output: f_x_sim, cross: [q_sim], amplitude: 0.2}
  - {name: sway, input: fy, output: f_y_sim, cross: [p_sim], amplitude: 0.2}
  - {name: heave, input: fz, output: f_z_sim, amplitude: 0.2}
  - {name: pitch-surge, input: q, output: f_x_sim, amplitude: 0.0872665}
  - {name: roll-sway, input: p, output: f_y_sim, amplitude: 0.0872665}
  - {name: surge-pitch, input: fx, output: q_sim, amplitude: 0.2}
  - {name: sway-roll, input: fy, output: p_sim, amplitude: 0.2}
