"""Campaign benchmarks: closed-loop 30-s flights per second on 1 and 2 Dask workers, and
the same flight through the ROS suite in lockstep for the ratio.

The flights are those of the example campaign (config/campaign-hover.yaml: moderate
turbulence, servos, a 2 m step, 100 Hz physics), each a whole run as a campaign runs it:
draw, trim, linearize with the modes and the closed-loop margin, fly, measure, and its
row written to Parquet. The clusters are started before the clock starts; each timing
includes the campaign's own set-up (the nominal design, the scatter of the plan).
"""
from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path

from heli_control.campaign.sections import run_flight, run_params
from heli_control.campaign.spec import load
from heli_control.closed_loop import fly
from heli_dynamics.model import XCellModel

from ..campaign.run import prepare, run_one
from ..campaign.runner import dask_client, run_campaign, warm_up

#: Runs per timed campaign (about 10 s on one worker).
RUNS = 300
#: Repeats of the single-flight timings (the median is reported).
REPEATS = 7


def example_spec():
    """The installed example campaign spec."""
    from ament_index_python.packages import get_package_share_directory
    return load(Path(get_package_share_directory('heli_tools')) / 'config'
                / 'campaign-hover.yaml')


def _median_seconds(action) -> float:
    samples = []
    for _ in range(REPEATS):
        start = time.perf_counter()
        action()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def _campaign_rate(spec, plan, workers: int) -> float:
    """Runs per second of ``spec`` on an embedded cluster of ``workers`` (started first)."""
    with dask_client(workers=workers) as client, tempfile.TemporaryDirectory() as out:
        client.run(warm_up, plan)     # each worker loads the compiled loop first
        start = time.perf_counter()
        outcome = run_campaign(spec, Path(out) / 'campaign', client.scheduler.address,
                               progress=False)
        elapsed = time.perf_counter() - start
    return outcome.ran / elapsed


def _ros_flight_seconds(spec) -> float:
    """Wall time [s] of the example's flight (its duration, physics rate, turbulence and
    servos; hover hold) through sim, linearizer and hover_hold in lockstep."""
    from .ros import bench_node, lockstep_cycles
    flight = spec.flight.flight
    cycles = round(flight.duration * flight.control_rate)
    params = (f'physics_rate:={flight.physics_rate}', f'odom_rate:={flight.control_rate}',
              f'initial_altitude:={flight.altitude}', 'turbulence:=moderate',
              'servo_dynamics:=true')
    with bench_node() as (node, executor):
        samples = lockstep_cycles(node, executor, cycles, flight.control_every, params)
    return sum(samples) / 1e3


def run(ros: bool = True) -> dict:
    """``campaign_flights_per_s`` (1 worker), ``campaign_flights_per_s_2w``,
    ``campaign_scaling_2w`` (their ratio), ``campaign_flight_ms`` (the compiled flight
    alone) and ``campaign_run_ms`` (a whole run, one process), and with ``ros``
    ``campaign_ros_flight_s`` and ``campaign_vs_ros_ratio`` (compiled flights per second
    on one worker over those through the ROS lockstep)."""
    spec = example_spec().with_runs(RUNS)
    plan = prepare(spec)
    warm_up(plan)
    draw = spec.sample(0)
    model = XCellModel(run_params(spec.params, draw))
    flight = run_flight(spec.flight.flight, draw, spec.turbulence_seed(0))
    figures = {'campaign_runs': RUNS,
               'campaign_flight_ms': 1e3 * _median_seconds(lambda: fly(model, flight,
                                                                        plan.design)),
               'campaign_run_ms': 1e3 * _median_seconds(lambda: run_one(plan, 0))}
    one = _campaign_rate(spec, plan, 1)
    two = _campaign_rate(spec, plan, 2)
    figures.update(campaign_flights_per_s=one, campaign_flights_per_s_2w=two,
                   campaign_scaling_2w=two / one)
    if ros:
        seconds = _ros_flight_seconds(spec)
        figures.update(campaign_ros_flight_s=seconds, campaign_vs_ros_ratio=one * seconds)
    return figures
