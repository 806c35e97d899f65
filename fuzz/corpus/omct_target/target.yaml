gain_scale_db: 3
phase_scale_deg: 30
points:
  - {input: p, output: p_sim, omega: 0.3, gain: 0.8, phase_deg: 15}
  - {input: p, output: p_sim, omega: 1.0, gain: 0.7, phase_deg: 10}
  - {input: fy, output: f_y_sim, omega: 3.0, gain: 0.5, phase_deg: -20}
