# The seed's Eq. (1), Hw(s) = K s/(s + omega), as a one-block chain on the
# aircraft roll attitude phi (rad) -> platform roll (rad), condition K = 1, omega = 0 (one-to-one roll).
# washout::Eq1ChainSpec() builds the same chain; `cybercue omct --washout one-to-one`
# and `--washout config/washout/eq1-one-to-one.yaml` give the same results.
channels:
  - name: roll-eq1
    input: phi
    output: roll
    blocks:
      - {type: gain, k: 1.0}
