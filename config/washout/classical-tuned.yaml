# The classical chain tuned for config/platform/simona.yaml on the MPC comparison motion set,
# written by: cybercue tune --spec config/tune/classical-simona.yaml --out DIR --jobs 1 (DIR/washout.yaml)
# Written by cybercue tune from config/tune/classical-simona.yaml
# base chain config/washout/classical.yaml, platform config/platform/simona.yaml
# tuned: scale.p = 0.3977, roll.blocks[0].omega = 0.08776, sway.blocks[0].omega = 4.683, scale.fx = 0.951
# stroke used 0.7957 (limit 0.800), leg speed used 0.3614 (knee 0.800), limiter idle on 4 records
# fidelity cost 3.0146355606245523: p 0.396 / 5.0 deg (medium); fx 0.989 / -25.2 deg
pilot_reference_point:
  aircraft: [0, 0, 0]   # m
  cabin: [0, 0, -1]      # m
scale: {fx: 0.951, fy: 0.6, fz: 0.6, p: 0.3977, q: 0.6, r: 0.6}
limit: {fx: 10, fy: 10, fz: 10, p: 1, q: 1, r: 1}   # m/s^2, rad/s
channels:
  - name: surge
    input: ax
    output: x
    blocks:
      - {type: high_pass, order: 3, omega: 2.5, zeta: 1, omega_b: 0.25, k: 1}
      - {type: integrator}
      - {type: integrator}
  - name: sway
    input: ay
    output: y
    blocks:
      - {type: high_pass, order: 3, omega: 4.683, zeta: 1, omega_b: 0.25, k: 1}
      - {type: integrator}
      - {type: integrator}
  - name: heave
    input: az
    output: z
    blocks:
      - {type: high_pass, order: 3, omega: 4, zeta: 1, omega_b: 0.25, k: 1}
      - {type: integrator}
      - {type: integrator}
  - name: roll
    input: phi_dot
    output: roll
    blocks:
      - {type: high_pass, order: 1, omega: 0.08776, k: 1}
      - {type: integrator}
  - name: pitch
    input: theta_dot
    output: pitch
    blocks:
      - {type: high_pass, order: 1, omega: 1, k: 1}
      - {type: integrator}
  - name: yaw
    input: psi_dot
    output: yaw
    blocks:
      - {type: high_pass, order: 1, omega: 0.5, k: 1}
      - {type: integrator}
  - name: pitch-tilt
    input: fx_s
    output: pitch
    blocks:
      - {type: low_pass, order: 2, omega: 5, zeta: 1, k: 1}
      - {type: gain, k: 0.10197162}
      - {type: rate_limit, rate: 0.05235988}
  - name: roll-tilt
    input: fy_s
    output: roll
    blocks:
      - {type: low_pass, order: 2, omega: 5, zeta: 1, k: 1}
      - {type: gain, k: -0.10197162}
      - {type: rate_limit, rate: 0.05235988}
