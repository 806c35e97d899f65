# Default simulated pilot for motionless conditions (seed Fig. 4 model).
# Seconds and rad/s; gains dimensionless (e, phi_w and u all in rad inside).
K_v: 1.4        # visual gain
T_L: 0.3        # s, visual lead
tau_v: 0.28     # s, visual delay
K_m: 0.0        # motion gain (no motion: phi_w = 0, so unused)
tau_m: 0.18     # s, motion delay
omega_nm: 10.0  # rad/s, neuromuscular frequency
zeta_nm: 0.25   # neuromuscular damping
remnant:        # n = K_n/(1 + T_n s) w, w unit-density white noise (docs/pilot.md)
  K_n: 0.0055   # rad s^0.5 (sigma_n = K_n/sqrt(2 T_n) = 0.0087 rad = 0.50 deg)
  T_n: 0.2      # s
