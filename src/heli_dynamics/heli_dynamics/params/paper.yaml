# The parameter set that reproduces the trim the paper publishes (Budiyono,
# Sudiyanto, Lesmana, eqs. 22-30). The paper's Table 1 gives 14 parameters; the
# others are those of the MIT model it builds on ([G15], base set `gavrilets`),
# except the constants below, which the paper used without stating them and
# which docs/paper-comparison.md establishes from its published numbers.
name: paper
description: X-Cell 60 as the paper computed its trim (air density, tail-rotor pitch and stabilizer sign established from eqs. 22-30).
base: gavrilets
parameters:
  field_elevation:
    value: 701.6144878138347
    unit: m
    source: >-
      the ISA density altitude of 1.1446 kg/m^3, the density established from
      the paper: T_MR/C_T_MR (eq. 22) gives 1.14457 and Q_MR/C_Q_MR 1.1446 with
      Omega = 167 rad/s, R = 0.775 m; T_TR/(f_t C_T_TR) (eq. 23) gives 1.1446
      too. A standard day at 701.6 m (Bandung, where the authors work, lies at
      768 m) has exactly that density (heli_dynamics.physics.atmosphere).
  pedal_offset:
    value: 0.0
    unit: rad
    source: >-
      the paper reports theta0_TR directly as the tail-rotor pitch (eq. 23) and
      names no offset; delta_ped is that pitch.
options:
  lateral_flapping_sign: physical
  # G4: the paper's forward-flight trim (eqs. 29-30: a1s > 0, theta = -11.63 deg) is
  # reproduced only with [G15]'s printed stabilizer sign (a1s within 3 %, theta within
  # 0.4 %); the physical sign gives a1s < 0 and theta 5 % smaller. The paper's own
  # forward-flight M_q (eq. 66) agrees with the physical sign instead, so the paper is
  # inconsistent here; gavrilets (the default set) keeps the physical sign.
  horizontal_fin_sign: as_printed
  fuselage_downwash: download
  tail_rotor_torque_axis: pitch
  tau_e_model: constant
  governor: false
