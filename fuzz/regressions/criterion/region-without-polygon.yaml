# Schroeder's rotational motion-fidelity criterion, as drawn in Fig. 6 of the
# seed (Pool et al., after Schroeder 1999, NASA TP-1999-208766): the washout's
# gain and phase error at 1 rad/s, with regions of high, medium and low
# fidelity.
#
# Source of the numbers: the vertices below are a reading of the seed's Fig. 6
# (axes: rotational gain 0..1, phase erPor 0..70 deg), not values quoted from
# the NASA report, which the seed only reproduces graphically. They reproduce
# the seed's classification of its four conditions: (1,0) and (1,0.5) high,
# (0.5,0.5) medium, (0-inf) low. Treat boundaries as approximate to a few
# degrees / hundredths of gain.
#
# Regions are tested in order; a point outside every polygon is `fallback`.
frequency_rad_s: 1.0
regions:
  - name: high
    polygon:   # [gain, phase_deg]
      - [0.60, 0.0]
      - [1.00, 0.0]
      - [1.00, 30.0]
      - [0.70, 30.0]
  - name: medium
fallback: low
