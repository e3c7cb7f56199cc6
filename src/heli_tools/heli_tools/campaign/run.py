"""One campaign run, start to end, without ROS: draw, trim, linearize, fly, measure.

The controller is designed once, on the nominal parameter set (:func:`prepare`), as the
``hover_hold`` node designs it from the linearizer: the hover trim out of ground effect,
the ``with_servos`` form when the servos are modelled (else ``full``), the LQR of
:mod:`heli_control.lqr` at the control period. Each run then flies its own vehicle (the
drawn parameters) with those nominal gains: the question a robustness campaign asks.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from heli_control.campaign.metrics import METRICS, estimate_metrics, flight_metrics, modal_metrics
from heli_control.campaign.sections import run_flight, run_params
from heli_control.campaign.spec import CampaignSpec
from heli_control.closed_loop import fly
from heli_control.lqr import Design, design
from heli_control.navigated import fly_on_estimate
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_linearizer.linearize import linear_model_at

#: Columns of the list-valued modal results (one entry per eigenvalue).
MODAL_LISTS = ('eig_real', 'eig_imag', 'damping', 'frequency')


@dataclass(frozen=True)
class Plan:
    """What every worker needs: the spec, the nominal design (None: open loop) and the
    linear-model form the design uses."""

    spec: CampaignSpec
    design: Design | None
    form: str

    @property
    def control_dt(self) -> float:
        """Control period [s]."""
        return 1.0 / self.spec.flight.flight.control_rate


def prepare(spec: CampaignSpec) -> Plan:
    """The plan of ``spec``: the nominal LQR hold design (or none for open loop)."""
    flight = spec.flight.flight
    form = 'with_servos' if flight.servos is not None else 'full'
    if spec.flight.controller == 'open_loop':
        return Plan(spec, None, form)
    model = XCellModel(spec.params)
    lin = linear_model_at(model, FlightCondition.hover(), form, flight.servos)
    gains = design(0.0, lin.a, lin.b, lin.state_names, lin.x_trim, lin.u_trim,
                   model.input_limits, 1.0 / flight.control_rate)
    return Plan(spec, gains, form)


def empty_row(index: int, draw: dict) -> dict:
    """A row of run ``index`` with its ``draw`` and every metric missing."""
    row = {'run': index, **draw, 'outcome': 'failed', 'message': '', 'passed': False}
    row.update({name: math.nan for name in METRICS})
    row.update({name: [] for name in MODAL_LISTS})
    return row


def run_one(plan: Plan, index: int) -> dict:
    """The result row of run ``index``: its draws, the outcome, the metrics and the modes.
    A run whose model cannot be trimmed or evaluated is a row with outcome ``failed`` and
    the reason, not an error: one bad corner of the distributions does not stop a campaign."""
    spec = plan.spec
    draw = spec.sample(index)
    row = empty_row(index, draw)
    flight = run_flight(spec.flight.flight, draw, spec.turbulence_seed(index))
    try:
        model = XCellModel(run_params(spec.params, draw))
        lin = linear_model_at(model, FlightCondition.hover(), plan.form, flight.servos)
        row.update(modal_metrics(lin, plan.design, plan.control_dt))
        if spec.flight.navigation == 'estimate':
            # the sensors' seed is the run's turbulence seed: one integer, two generators
            navigated = fly_on_estimate(model, flight, plan.design,
                                        sensor_seed=flight.turbulence_seed,
                                        gps_outage=spec.flight.gps_outage)
            result = navigated.flight
            row.update(estimate_metrics(navigated.compared, spec.flight.hold_window))
        else:
            result = fly(model, flight, plan.design)
    except (ArithmeticError, RuntimeError, ValueError) as err:
        row['message'] = f'{type(err).__name__}: {err}'[:200]
        return row
    row['outcome'] = result.outcome
    row.update(flight_metrics(result, flight.setpoints, spec.flight.hold_window,
                              spec.flight.settle_band, plan.control_dt))
    row['passed'] = result.outcome == 'completed' and all(
        r.met(row[r.metric]) for r in spec.requirements)
    return row


def run_batch(plan: Plan, indices) -> list[dict]:
    """The rows of the runs ``indices`` (one Dask task)."""
    return [run_one(plan, int(index)) for index in indices]
