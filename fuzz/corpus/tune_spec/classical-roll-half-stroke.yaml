# The complete classical chain (config/washout/classical.yaml) tuned for the
# roll task on the half-stroke platform (docs/cueing-design.md section 5):
# which roll-channel settings give the best roll cue at 1 rad/s while the
# limiter stays idle. The roll channel's cue (scale.p, its high-pass break
# frequency) competes for stroke with the sway channel, which cues the
# gravity component g*phi_S the cabin's own roll puts into the specific force
# (a_y = f_y + g phi_S, washout/chain.h); its break frequency is tuned too.
#   cybercue tune --spec config/tune/classical-roll-half-stroke.yaml --out DIR --jobs 2
# The result is not an Eq. (1) condition: fly it with
#   cybercue simulate --condition one-to-one --platform config/platform/simona-half-stroke.yaml --washout DIR/washout.yaml --out run.csv
platform: ../platform/simona-half-stroke.yaml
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
motion:
  closed_loop:
    - {condition: one-to-one, runs: 2, seed: 1}
    - {condition: k1-w0.5, runs: 2, seed: 1}
  aircraft: [bank-to-bank.csv]      # see seed-roll-half-stroke.yaml
objective:
  type: schroeder
  channels: [p]
constraints:
  stroke_margin: 0.05
search:
  global_evals: 120
  local_evals: 30
  pareto_points: 6
  pareto_min_stroke: 0.2
