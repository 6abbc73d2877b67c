description: "E4 (es_light: light turbulence) over a link with 200 ms latency (10 ticks) and up to 60 ms jitter: the receiver dead-reckons every leader state over its age, the ES still converges (docs/faults.md)"
duration_s: 1500.0
seed: 1
turbulence: light
initial: {xi_b: 10.0, eta_b: 2.0, zeta_b: -0.8}
commands:
  - {time_s: 0.0, xi_b: 10.0, eta_b: 1.45, zeta_b: -0.45}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10, steady_aileron: allocated}
extremum_seeking: {enabled: true}
link: {latency_ticks: 10, jitter_ticks: 3}
