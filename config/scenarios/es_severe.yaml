description: "Severe turbulence from the start (L2425-L2429: formation flight disengaged): the follower comes in as in es_moderate; the supervisor recognises the air and keeps it out of the strong wake (docs/extremum-seeking.md S17)"
duration_s: 600.0
seed: 1
turbulence: severe
initial: {xi_b: 10.0, eta_b: 2.0, zeta_b: -0.8}
commands:
  - {time_s: 0.0, xi_b: 10.0, eta_b: 1.45, zeta_b: -0.45}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10}
extremum_seeking: {enabled: true}
# the wake where the leader flew t* earlier: its course swings 0.035 b of Eq. 3.14's eta here (docs/model-choices.md D10)
wake_frame: path
