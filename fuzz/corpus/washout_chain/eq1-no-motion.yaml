# The seed's Eq. (1), Hw(s) = K s/(s + omega), as a one-block chain on the
# aircraft roll attitude phi (rad) -> platform roll (rad), condition K = 0 (no motion).
# washout::Eq1ChainSpec() builds the same chain; `cybercue omct --washout no-motion`
# and `--washout config/washout/eq1-no-motion.yaml` give the same results.
channels:
  - name: roll-eq1
    input: phi
    output: roll
    blocks:
      - {type: gain, k: 0.0}
