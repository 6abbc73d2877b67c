description: "E4 with severe turbulence from 700 s to 1000 s, after the hold (L2425-L2429): the supervisor takes the follower out of the strong wake while it lasts and seeks again once the air has calmed (docs/extremum-seeking.md S17)"
duration_s: 1800.0
seed: 1
turbulence: light
turbulence_schedule:
  - {time_s: 700.0, level: severe}
  - {time_s: 1000.0, level: light}
initial: {xi_b: 10.0, eta_b: 2.0, zeta_b: -0.8}
commands:
  - {time_s: 0.0, xi_b: 10.0, eta_b: 1.45, zeta_b: -0.45}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10, steady_aileron: allocated}
extremum_seeking: {enabled: true}
# the wake where the leader flew t* earlier: its course swings 0.035 b of Eq. 3.14's eta here (docs/model-choices.md D10)
wake_frame: path
