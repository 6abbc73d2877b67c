description: "E5, Fig. 7.17 (L2447-L2460): light turbulence, the wake shifts 0.2 b down at 700 s, 30 s dither; formation-hold brings the follower into the green zone at (1.45, -0.45)"
duration_s: 2400.0
seed: 1
turbulence: light
initial: {xi_b: 10.0, eta_b: 2.0, zeta_b: -0.8}
commands:
  - {time_s: 0.0, xi_b: 10.0, eta_b: 1.45, zeta_b: -0.45}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10, steady_aileron: allocated}
extremum_seeking: {enabled: true}
wake_shift: {time_s: 700.0, zeta_b: 0.2}
