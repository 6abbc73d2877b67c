# Extremum-seeking supervisor (thesis Ch. 7, L2261-L2371). Gains and amplitudes were lost
# (L2371: "included in Appendix A", they are not): the values below were tuned here
# (docs/extremum-seeking.md). Separations in wingspans, angles in degrees.
period_s: 30.0                    # dither period T_p (L2349); 20 s variant in es_dither20
amplitude_eta_b: 0.04             # command amplitudes; realised about 0.02 b (L2375)
amplitude_zeta_b: 0.04
gain_eta_b_per_deg_s: 0.3         # integrator gains K_eta, K_zeta in the green zone (docs/extremum-seeking.md S1)
gain_zeta_b_per_deg_s: 0.3
sync_periods: 2                   # phase synchronisation: "two or more periods" (L2311); the phase is
                                  # taken over the last, after the dither-onset transient has decayed
demodulation: separation          # separation (the gradient in the flown separations) | decoupled (solves the two lags' cross-talk) | per_axis (the thesis, L2274)
objective: wake_lift              # wake_lift (the wake's lift by the vertical force balance, as the angle of attack it saves;
                                  # docs/extremum-seeking.md S11) | pitch (Eq. 7.2, Theta - Theta_z with the observer below)
pitch_reference: isolated_model   # objective pitch's Theta_z: isolated_model (the linear model on the actuator commands) | trim (the trim pitch)
observer_washout_ratio: 0.1       # observer input wash-out at this fraction of the dither frequency (docs/extremum-seeking.md S4)
fine_scale: 0.5                   # yellow zone: gains halved (L2358) ...
fine_dither_scale: 1.0            # ... amplitudes kept (L2358 halves them: 0.5; docs/extremum-seeking.md S10)
hold_margin_start_eta_b: 0.02     # an optimum on the no-fly boundary is held, dither off, this far outside it ...
hold_margin_sigmas: 4.0           # ... then (after one period) where the flown eta's mean is this many of its
hold_margin_min_eta_b: 0.005      # standard deviations outside it, and at least this far (docs/extremum-seeking.md S9);
hold_sigma_periods: 10            # the deviation: within a period, pooled over the last this many periods
estimate_rate_max_b_s: 0.003      # the optimum estimate moves at most this fast (0.18 m/s): ES stays slow
reengage_margin_deg: 0.05         # after stopping, re-engage once the mean pitch rose this much (and above 3.9 deg)
shift_rise_deg: 0.1               # the objective this far above its last period's mean: the wake moved (S13) ...
shift_guard_eta_b: 0.0            # ... or the follower within this of the no-fly boundary:
shift_widen_eta_b: 0.2            # the estimate steps this far out and the search restarts with the phase sync
turbulent_accel_m_s2: 0.15        # the follower's vertical acceleration spread (over a period) above which the air
                                  # is rough: settling, boundary and wake-step tests scaled by the noise (S16)
zones:                            # Table 7.1 (L2362-L2369)
  no_fly_eta_b: 1.0               # gray: eta < 1
  green_eta_max_b: 1.5            # green: 1 < eta < 1.5, |zeta| < 0.5
  green_zeta_max_b: 0.5
  gain_pitch_deg: 4.1             # yellow below 4.1 deg mean pitch
  optimum_pitch_deg: 3.9          # red below 3.9 deg: ES off, hold the estimate
severe_air:                       # severe turbulence: ES stopped, the follower out of the strong wake (S17; L2425-L2429)
  recognise_window_s: 2.0         # recognised when the RMS of the gusts both aircraft measure over this window ...
  recognise_gust_m_s: 3.0         # ... exceeds this (2 s windows: moderate air below 2.8 m/s, severe's median 4.4)
  calm_window_s: 60.0             # calm again once the RMS over a whole window of this length ...
  calm_gust_m_s: 2.5              # ... is below this (60 s windows: moderate below 1.7 m/s, severe above 3.5)
  retreat_margin_b: 0.5           # the retreat's command: this far beyond link.yaml's retreat.safe_eta_b
                                  # (about 6 sigma of the flown eta in severe air, 0.087 b)
