# Classical washout (Reid & Nahon, "Flight simulation motion-base drive
# algorithms: Part 1", UTIAS Report 296, 1985; structure as in Schmidt &
# Conrad 1970), the complete 6-DOF chain (washout/chain.h):
#   f (at the pilot reference point) -> scale, limit -> f_s
#   w = (p, q, r)                    -> scale, limit -> w_s
#   translation: a = L_IS(beta_S)(f_s - g e_z) + g e_z   (rotation into the
#                inertial frame with the gravity term; ax, ay, az)
#                -> high-pass (3rd order) -> double integration -> x, y, z
#   rotation:    Euler-rate transform T_s(beta_S) w_s (phi_dot, theta_dot,
#                psi_dot) -> high-pass (1st order) -> integration -> roll, pitch, yaw
#   tilt coordination: f_s (fx_s, fy_s) -> low-pass (2nd order) -> 1/g
#                -> rate limit 3 deg/s -> pitch / roll tilt, added to the
#                rotational channels; beta_S is the sum.
# Because the translational channel sees the tilt's own gravity component
# (a_x = f_sx - g theta_S linearised), it does not double-cue the low
# frequencies the tilt already provides (Reid & Nahon's formulation).
# Stated simplifications: the tilt is small-angle (theta = f/g, not asin) and
# the Euler-rate transform uses the attitude of the previous 10 ms tick.
# Parameter values are representative of the classical-washout literature
# (second-order break frequencies of 2-4 rad/s with zeta = 1 and a third pole
# near 0.25 rad/s for translation, ~1 rad/s rotational break frequencies, tilt
# low-pass ~5 rad/s, tilt rate limit 3 deg/s, scale factors 0.5-0.7). They are
# a starting point for tuning, not the values of any particular simulator.
#
# Units: input fx, fy, fz in m/s^2 (specific force minus its level-flight
# 1 g), p, q, r in rad/s; outputs x, y, z in m and roll, pitch, yaw in rad.
# Tilt sign: a forward specific force fx > 0 is cued by pitch up (+theta,
# fx = g sin theta); a rightward fy > 0 by roll left (-phi, fy = -g sin phi).
pilot_reference_point:
  aircraft: [0.0, 0.0, 0.0]   # m: the aircraft model supplies f at the pilot's head
  cabin: [0.0, 0.0, -1.0]     # m: the pilot's head 1 m above the platform origin
                              # (an assumed cabin layout; set it for your cabin)
scale: {fx: 0.6, fy: 0.6, fz: 0.6, p: 0.6, q: 0.6, r: 0.6}
limit: {fx: 10.0, fy: 10.0, fz: 10.0, p: 1.0, q: 1.0, r: 1.0}   # m/s^2, rad/s
channels:
  - name: surge
    input: ax
    output: x
    blocks:
      - {type: high_pass, order: 3, omega: 2.5, zeta: 1.0, omega_b: 0.25}
      - {type: integrator}          # m/s
      - {type: integrator}          # m
  - name: sway
    input: ay
    output: y
    blocks:
      - {type: high_pass, order: 3, omega: 4.0, zeta: 1.0, omega_b: 0.25}
      - {type: integrator}
      - {type: integrator}
  - name: heave
    input: az
    output: z
    blocks:
      - {type: high_pass, order: 3, omega: 4.0, zeta: 1.0, omega_b: 0.25}
      - {type: integrator}
      - {type: integrator}
  - name: roll
    input: phi_dot
    output: roll
    blocks:
      - {type: high_pass, order: 1, omega: 1.0}
      - {type: integrator}          # rad
  - name: pitch
    input: theta_dot
    output: pitch
    blocks:
      - {type: high_pass, order: 1, omega: 1.0}
      - {type: integrator}
  - name: yaw
    input: psi_dot
    output: yaw
    blocks:
      - {type: high_pass, order: 1, omega: 0.5}
      - {type: integrator}
  - name: pitch-tilt
    input: fx_s
    output: pitch
    blocks:
      - {type: low_pass, order: 2, omega: 5.0, zeta: 1.0}
      - {type: gain, k: 0.10197162}   # 1/g, rad per m/s^2 (small angle)
      - {type: rate_limit, rate: 0.05235988}   # 3 deg/s in rad/s
  - name: roll-tilt
    input: fy_s
    output: roll
    blocks:
      - {type: low_pass, order: 2, omega: 5.0, zeta: 1.0}
      - {type: gain, k: -0.10197162}  # -1/g
      - {type: rate_limit, rate: 0.05235988}
