description: "E6 (L2456): extremum seeking in moderate turbulence, where the separation noise (>0.05 b) buries the 0.02 b dither, 30 s dither; formation-hold brings the follower into the green zone at (1.45, -0.45)"
duration_s: 1500.0
seed: 1
turbulence: moderate
initial: {xi_b: 10.0, eta_b: 2.0, zeta_b: -0.8}
commands:
  - {time_s: 0.0, xi_b: 10.0, eta_b: 1.45, zeta_b: -0.45}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10}
extremum_seeking: {enabled: true}
