K_v: 1.0
T_L: 0.2
tau_v: 0.28
K_m: 2
tau_m: 0.18
omega_nm: 10
zeta_nm: 0.25
remnant: {{K_n: 0.01}: 1}
