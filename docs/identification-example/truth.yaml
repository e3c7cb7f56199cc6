# The vehicle of the worked example in docs/identification.md: the X-Cell of the
# gavrilets set with a stiffer rotor hub, quicker and more sensitive flapping and a
# heavier tail (as another blade set and a tail-mounted battery would give). heli identify
# must find these values back from flight logs, starting from gavrilets.
name: identification-example-truth
base: gavrilets
parameters:
  K_beta:
    value: 64.8
    unit: N m/rad
    source: gavrilets' 54 N m/rad + 20 % (the example's truth)
  tau_e:
    value: 0.085
    unit: s
    source: gavrilets' 0.1 s - 15 % (the example's truth)
  B_dlat:
    value: 4.62
    unit: rad/rad
    source: gavrilets' 4.2 + 10 % (the example's truth)
  I_zz:
    value: 0.35
    unit: kg m^2
    source: gavrilets' 0.28 kg m^2 + 25 % (the example's truth)
