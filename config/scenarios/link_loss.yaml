description: "Extremum seeking from (1.2, -0.1), no turbulence, with the link lost for good at 420 s, after the ES found the optimum (269 s): the follower stops seeking and moves out beyond a safe separation (eta >= 1.5) behind the dead-reckoned leader (docs/faults.md)"
duration_s: 600.0
seed: 1
turbulence: none
initial: {xi_b: 10.0, eta_b: 1.2, zeta_b: -0.1}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10, steady_aileron: allocated}
extremum_seeking: {enabled: true}
link: {lost_from_s: 420.0}
