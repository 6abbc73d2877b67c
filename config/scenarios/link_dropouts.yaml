description: "E4 (es_light: light turbulence) over a link that loses 20 % of the states at random, has 0.4 s bursts (one a minute on average) and corrupts 1 % (NaN or out of range): short gaps are dead-reckoned, corrupt states rejected (docs/faults.md)"
duration_s: 1500.0
seed: 1
turbulence: light
initial: {xi_b: 10.0, eta_b: 2.0, zeta_b: -0.8}
commands:
  - {time_s: 0.0, xi_b: 10.0, eta_b: 1.45, zeta_b: -0.45}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10, steady_aileron: allocated}
extremum_seeking: {enabled: true}
link: {dropout_probability: 0.2, burst_rate_per_s: 0.0167, burst_duration_s: 0.4, corruption_probability: 0.01, corruption: mixed}
