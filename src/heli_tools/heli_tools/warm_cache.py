"""Fill numba's on-disk cache with the suite's compiled hot path, once.

``scripts/setup`` runs this (``python -m heli_tools.warm_cache``) after the colcon build,
so the sim node, the campaigns' workers and the test processes load the compiled model
from the cache instead of each compiling it, and none of them writes the cache at the
same time as another. It flies, for a few steps each, what the suite compiles: the
simulator in turbulence with servos, a gust and the ground, a vertical descent in the
vortex ring, the trim and linearization, the campaigns' closed loop with the hold law,
the learning environments' batch (truth, sensors and estimate, calm and turbulent; the
estimate compiles the navigation filter's kernels) and the benchmark's turbulent run. A
function it misses is still compiled where it is first called (numba writes its cache
atomically); it only costs that process the time.
"""
from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from heli_control.closed_loop import Flight, Setpoint, fly
from heli_control.lqr import design
from heli_dynamics import jit
from heli_dynamics.actuators import Servos, ServoSpec
from heli_dynamics.air import Air
from heli_dynamics.condition import FlightCondition
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.simulator import Simulator
from heli_dynamics.trim import find_trim
from heli_linearizer.linearize import linearize
from heli_tools.bench import model as bench_model

#: The sim's default physics step [s].
DT = 0.005


def _simulator(model: XCellModel) -> None:
    """The sim node's path: turbulence, servos, a gust, ground effect, a vortex ring."""
    air = Air(model.params)
    air.configure({'wind_speed': 3.0, 'wind_from_deg': 30.0, 'wind_profile': 'log',
                   'turbulence': 'moderate', 'turbulence_sigma': 1.0, 'turbulence_seed': 1})
    sim = Simulator(model, DT, air, Servos(ServoSpec(), DT, model.input_limits))
    sim.reset(FlightCondition.hover(), 1.0)
    air.add_gust(np.array([1.0, 0.0, 0.5]), np.full(3, 10.0), 0.0, sim.attitude)
    sim.step(20)
    sim.reset(FlightCondition.hover(), 0.0)
    sim.step(5)
    sim.reset(FlightCondition.steady(4.0, -np.pi / 2), 50.0)
    sim.step(5)


def _closed_loop(model: XCellModel) -> None:
    """The campaigns' compiled loop with the hold law, with and without servos."""
    lin = linearize(model, find_trim(model, FlightCondition.hover()))
    for plant, servos in ((lin.with_servos(), ServoSpec()), (lin, None)):
        gains = design(0.0, plant.a, plant.b, plant.state_names, plant.x_trim, plant.u_trim,
                       model.input_limits, 0.02)
        flight = Flight(duration=0.1, altitude=10.0, sigma_w=1.0, turbulence_seed=1,
                        setpoints=(Setpoint(0.0, (1.0, 0.0, 0.0), 0.1),), servos=servos)
        fly(model, flight, gains)


def _environments() -> None:
    """heli_gym's batch: the fleet's step, the judge, the sensors' specific force, the
    navigation filter's kernels (the estimate observation)."""
    from heli_gym.vector import HeliVectorEnv
    for options in ({}, {'turbulence': 'moderate', 'observation': 'sensors'},
                    {'observation': 'estimate'}):
        batch = HeliVectorEnv(2, **options)
        batch.reset(seed=0)
        batch.step(np.zeros((2, 4)))


#: The two halves of the work, each compiled by one process of ``scripts/setup`` at the same
#: time as the other (the simulator's step and the closed loop's are separate compiled
#: functions; both halves share only the model's smaller kernels).
PARTS = {1: ('simulator', 'benchmark', 'environments'), 2: ('closed loop',)}


def warm(part: int | None = None) -> None:
    """Compile (or load) the functions of ``part`` (1 or 2; None: both) of :data:`PARTS`,
    each stage's time on stderr."""
    model = XCellModel(load_params('gavrilets'))
    stages = {'simulator': lambda: _simulator(model), 'closed loop': lambda: _closed_loop(model),
              'environments': _environments,
              'benchmark': lambda: bench_model.run(repeats=1)}
    names = PARTS[part] if part is not None else tuple(stages)
    for name in names:
        start = time.monotonic()
        stages[name]()
        print(f'[setup] numba cache: {name} in {time.monotonic() - start:.0f} s', file=sys.stderr)


def main(argv=None) -> int:
    """``python -m heli_tools.warm_cache [--part 1|2]``: warm the cache (nothing to do when
    not compiled); exit 0, 2 for a bad argument."""
    parser = argparse.ArgumentParser(prog='python -m heli_tools.warm_cache')
    parser.add_argument('--part', type=int, choices=sorted(PARTS), help='one half of the work')
    args = parser.parse_args(argv)
    if jit.ENABLED:
        warm(args.part)
    return 0


if __name__ == '__main__':
    sys.exit(main())
