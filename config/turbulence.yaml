# von Karman turbulence at 12 192 m (thesis L916-L918; MIL-F-8785C, docs/model-choices.md E1).
scale_length_m: 762.0          # L_u = L_v = L_w (2500 ft), constant above 610 m
noise_power: 3.141592653589793 # band-limited white noise power pi (two-sided PSD height)
intensity_m_s:                 # sigma_u = sigma_v = sigma_w
  light: 0.06
  moderate: 1.3
  severe: 4.7
gust_injection: aerodynamics     # sensors measure the rigid body; 'states': gusts added to the fed-back states (L916)
