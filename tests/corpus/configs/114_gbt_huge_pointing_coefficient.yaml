# corpus: a pointing coefficient so large that the pointing r.m.s. overflows
problem:
  name: gbt
  parameters:
    length_unit: in
    error_unit: mil
    feed_arm_points:
    - - 58.391
      - 150.161
      - 0.0
    - - -29.753
      - 166.683
      - 51.123
    - - -29.753
      - 166.683
      - -51.123
    - - -163.08
      - 82.478
      - 51.123
    - - -163.08
      - 82.478
      - -51.123
    - - -17.798
      - 70.29
      - -12.25
    platform_points:
    - - 57.225
      - 39.219
      - 0.0
    - - -30.15
      - 55.703
      - 51.123
    - - -30.15
      - 55.703
      - -51.123
    - - -40.493
      - 48.375
      - 51.123
    - - -40.493
      - 48.375
      - -51.123
    - - -18.495
      - 48.856
      - 45.473
    frame_angle_deg: 36.7
    rotation_centre:
    - 0.0
    - 0.0
    - 0.0
    configurations:
    - name: home
      pose:
      - 0.0
      - 0.0
      - 0.0
      - 0.0
      - 0.0
      - 0.0
    - name: extreme
      pose:
      - 17.95
      - -24.34
      - 1.25
      - 0.0
      - 0.0
      - 0.0
    actuator_sigma: 0.00075
    max_actuator_error: 0.00225
    correlation_groups:
    - actuators:
      - 1
      - 2
      - 3
      gamma: 0.0
    - actuators:
      - 4
      - 5
      gamma: 0.0
    correlation_sweep_max: 0.99
    correlation_sweep_steps: 100
    pointing:
      arcsec_per_mil:
      - 1.0e+300
      - 0.054
      - -0.096
      arcsec_per_arcsec:
      - 0.13
      - 0.0
      - 0.15
algorithm:
  name: nsga2
output:
  root: results
