# The seed's Eq. (1), Hw(s) = K s/(s + omega), as a one-block chain on the
# aircraft roll attitude phi (rad) -> platform roll (rad), condition K = 0.5, omega = 0.5 rad/s.
# washout::Eq1ChainSpec() builds the same chain; `cybercue omct --washout k0.5-w0.5`
# and `--washout config/washout/eq1-k0.5-w0.5.yaml` give the same results.
channels:
  - name: roll-eq1
    input: phi
    output: roll
    blocks:
      - {type: high_pass, order: 1, k: 0.5, omega: 0.5}
