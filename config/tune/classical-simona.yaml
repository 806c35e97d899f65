# The classical chain (config/washout/classical.yaml) tuned for
# config/platform/simona.yaml on the MPC comparison's motion set (the roll
# task, bank-to-bank, surge steps, the JSBSim c172 flight): the baseline of
# docs/cueing-mpc.md.
#   cybercue tune --spec config/tune/classical-simona.yaml --out DIR --jobs 2
# DIR/washout.yaml is shipped as config/washout/classical-tuned.yaml.
platform: ../platform/simona.yaml
chain: ../washout/classical.yaml
parameters:
  - path: scale.p                    # roll-rate scale, -
    min: 0.2
    max: 1.0
  - path: roll.blocks[0].omega       # roll high-pass break frequency, rad/s
    min: 0.05
    max: 3.0
    log: true
  - path: sway.blocks[0].omega       # sway high-pass (3rd order) break frequency, rad/s
    min: 1.0
    max: 8.0
  - path: scale.fx                   # surge scale, -
    min: 0.2
    max: 1.0
motion:
  closed_loop:
    - {condition: one-to-one, runs: 1, seed: 1}
  aircraft: [bank-to-bank.csv, surge-steps.csv, jsbsim-c172-manoeuvres.csv]
objective:
  type: schroeder
  channels: [p, fx]
constraints:
  stroke_margin: 0.05
search:
  global_evals: 30
  local_evals: 10
  pareto_points: 4
  pareto_min_stroke: 0.2
