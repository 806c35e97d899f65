# The seed's Eq. (1), Hw(s) = K s/(s + omega), as a one-block chain on the
# aircraft roll attitude phi (rad) -> platform roll (rad), condition K = 1,
# omega = 0.5 rad/s. washout::Eq1ChainSpec() builds the same chain for any
# condition; this file shows the YAML form.
channels:
  - name: roll-eq1
    input: phi
    output: roll
    blocks:
      - {type: high_pass, order: 1, k: 1.0, omega: 0.5}
