# The seed's roll task alone (no manoeuvre) on the half-stroke platform
# (docs/cueing-design.md section 5): does it constrain Eq. (1) at all?
#   cybercue tune --spec config/tune/seed-roll-task-only-half-stroke.yaml --out DIR --jobs 2
# Same parameters and objective as seed-roll-half-stroke.yaml; the motion set
# is one closed-loop run of each of the seed's four conditions.
platform: ../platform/simona-half-stroke.yaml
chain: ../washout/eq1-k1-w0.5.yaml
parameters:
  - path: roll-eq1.blocks[0].k       # K_phi, -
    min: 0.1
    max: 1.0
  - path: roll-eq1.blocks[0].omega   # omega_phi, rad/s
    min: 0.02
    max: 4.0
    log: true
motion:
  closed_loop:
    - {condition: no-motion, runs: 1, seed: 1}
    - {condition: k0.5-w0.5, runs: 1, seed: 1}
    - {condition: k1-w0.5, runs: 1, seed: 1}
    - {condition: one-to-one, runs: 1, seed: 1}
objective: {type: schroeder, channels: [p]}
search: {global_evals: 120, local_evals: 40, pareto_points: 6, pareto_min_stroke: 0.05}
