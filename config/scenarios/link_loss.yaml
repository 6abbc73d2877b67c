description: "E1 (es_nominal) with the link lost for good at 900 s, after the ES found the optimum: the follower stops seeking and holds a safe separation (eta >= 1.5) behind the dead-reckoned leader (docs/faults.md)"
duration_s: 1200.0
seed: 1
turbulence: none
initial: {xi_b: 10.0, eta_b: 2.0, zeta_b: -0.8}
commands:
  - {time_s: 0.0, xi_b: 10.0, eta_b: 1.45, zeta_b: -0.45}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10}
extremum_seeking: {enabled: true}
link: {lost_from_s: 900.0}
