description: "Extremum seeking from (1.2, -0.1), no turbulence, with a 5 s link blackout at 420 s, after the ES found the optimum (269 s): the follower stops seeking and starts to retreat after 1 s, and resumes (approaching the optimum it had found) once the link is back (docs/faults.md)"
duration_s: 700.0
seed: 1
turbulence: none
initial: {xi_b: 10.0, eta_b: 1.2, zeta_b: -0.1}
complementary_filter: {mode: rudder_thrust, diff_thrust_limit_fraction: 0.10, steady_aileron: allocated}
extremum_seeking: {enabled: true}
link: {blackouts: [{start_s: 420.0, duration_s: 5.0}]}
