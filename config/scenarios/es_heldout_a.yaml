description: "Held-out start for the ES (docs/extremum-seeking.md; not used for tuning): from (1.2, -0.35), none turbulence, no separation commands"
duration_s: 1500.0
seed: 1
turbulence: none
initial: {xi_b: 10.0, eta_b: 1.2, zeta_b: -0.35}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10, steady_aileron: allocated}
extremum_seeking: {enabled: true}
