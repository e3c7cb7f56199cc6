"""The figures of docs/navigation.md (``heli navigation-report``): on fixed seeds and in
four conditions (calm, moderate turbulence, an 8 m/s wind, a 5-s GNSS outage),

* the navigation filter's errors against the truth while the LQR hold flies on it
  (:func:`heli_control.navigated.fly_on_estimate`, the flight a campaign with
  ``controller.navigation: estimate`` flies): 30-s hovers at 10 m, seeds 0 to 4, 200 Hz
  physics, the errors from 5 s on;
* each pilot's hold error on the truth in heli_gym/Hover-v0 (``heli evaluate``, ten
  30-s episodes, seeds 0 to 9): the LQR on the truth, the LQR on the estimate
  (``observation=estimate``), the robust truth policy and the sensors policy."""
from __future__ import annotations

import math

from heli_control.closed_loop import Flight
from heli_control.lqr import design
from heli_control.navigated import fly_on_estimate
from heli_dynamics.actuators import ServoSpec
from heli_dynamics.air import SteadyWind
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.turbulence import intensity
from heli_linearizer.linearize import linear_model_at

#: The conditions: name -> (campaign-flight changes, heli_gym options).
OUTAGE = (10.0, 15.0)
CONDITIONS = {
    'calm': ({}, {}),
    'moderate turbulence': ({'sigma_w': intensity('moderate')}, {'turbulence': 'moderate'}),
    '8 m/s wind': ({'wind': SteadyWind(8.0)}, {'wind_speed': 8.0}),
    '5-s GNSS outage at 10 s': ({}, {'gps_outage_start': OUTAGE[0],
                                     'gps_outage_seconds': OUTAGE[1] - OUTAGE[0]}),
}
#: The pilots: name -> (heli evaluate's policy, its options).
PILOTS = {
    'LQR on the truth': ('lqr', {}),
    'LQR on the estimate': ('lqr', {'observation': 'estimate'}),
    'robust truth policy': ('hover_robust_ppo.npz', {}),
    'sensors policy': ('hover_sensors_ppo.npz', {'observation': 'sensors'}),
}
SEEDS, EPISODES = range(5), 10


def filter_errors() -> dict:
    """Condition -> the largest over the seeds of each error's RMS and max (estimate_errors'
    keys: m, m/s, rad)."""
    model = XCellModel(load_params('gavrilets'))
    lin = linear_model_at(model, FlightCondition.hover(), 'with_servos', ServoSpec())
    gains = design(0.0, lin.a, lin.b, lin.state_names, lin.x_trim, lin.u_trim,
                   model.input_limits, 0.02)
    out = {}
    for name, (changes, _) in CONDITIONS.items():
        rows = []
        for seed in SEEDS:
            flight = Flight(duration=30.0, altitude=10.0, physics_rate=200.0,
                            turbulence_seed=seed, **changes)
            result = fly_on_estimate(model, flight, gains, sensor_seed=seed,
                                     gps_outage=OUTAGE if 'outage' in name else ())
            assert result.flight.outcome == 'completed', (name, seed, result.flight.outcome)
            rows.append(result.errors(5.0))
        out[name] = {k: (max(r[k][0] for r in rows), max(r[k][1] for r in rows))
                     for k in rows[0]}
    return out


def pilot_figures() -> dict:
    """(pilot, condition) -> heli evaluate's figures."""
    from heli_control.ros.policy_node import installed_policy
    from heli_gym.evaluate import evaluate, policy_of
    out = {}
    for pilot, (policy, options) in PILOTS.items():
        source = policy if policy == 'lqr' else installed_policy(policy)
        for condition, (_, env) in CONDITIONS.items():
            out[pilot, condition] = evaluate(policy_of(source), 'heli_gym/Hover-v0', EPISODES,
                                             0, **options, **env)
    return out


def markdown() -> str:
    """Both tables, in markdown."""
    lines = ['| condition | position RMS / max [m] | horizontal RMS [m] | vertical RMS [m] | '
             'velocity RMS / max [m/s] | tilt RMS / max [deg] | heading RMS / max [deg] |',
             '|---|---|---|---|---|---|---|']
    for name, e in filter_errors().items():
        deg = math.degrees
        lines.append(f'| {name} | {e["position"][0]:.2f} / {e["position"][1]:.2f} | '
                     f'{e["horizontal"][0]:.2f} | {e["vertical"][0]:.2f} | '
                     f'{e["velocity"][0]:.3f} / {e["velocity"][1]:.3f} | '
                     f'{deg(e["tilt"][0]):.1f} / {deg(e["tilt"][1]):.1f} | '
                     f'{deg(e["heading"][0]):.1f} / {deg(e["heading"][1]):.1f} |')
    lines += ['', '| pilot | ' + ' | '.join(CONDITIONS) + ' |',
              '|---|' + '---|' * len(CONDITIONS)]
    figures = pilot_figures()
    for pilot in PILOTS:
        cells = []
        for condition in CONDITIONS:
            f = figures[pilot, condition]
            cells.append(f'{f["rms_hold_error_m"]:.2f} / {f["max_hold_error_m"]:.2f}'
                         + (f', {f["crashes"]} crashes' if f['crashes'] else ''))
        lines.append(f'| {pilot} | ' + ' | '.join(cells) + ' |')
    return '\n'.join(lines) + '\n'

