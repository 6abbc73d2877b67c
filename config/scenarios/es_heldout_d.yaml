description: "Held-out start for the ES (docs/extremum-seeking.md; not used for tuning): from (1.5, 0.0), light turbulence, no separation commands"
duration_s: 1500.0
seed: 5
turbulence: light
initial: {xi_b: 10.0, eta_b: 1.5, zeta_b: 0.0}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10, steady_aileron: allocated}
extremum_seeking: {enabled: true}
