"""JSBSim's AH-1S as the reference for step throughput (benchmark only, optional).

JSBSim (the ``jsbsim`` package, an optional extra: ``scripts/bench`` installs it) runs
its models through a C++ core. The figure is the step rate of a fixed-step run of 10 s
of flight of the AH-1S Cobra it ships, at its default step (1/120 s), as fast as
possible: a Python loop of ``FGFDMExec.run()``, one call into C++ per step.
"""
from __future__ import annotations

import statistics
import time

#: Seconds of flight of each timed run.
FLIGHT_SECONDS = 10.0


def available() -> bool:
    """True when the jsbsim package can be imported."""
    try:
        import jsbsim  # noqa: F401
    except ImportError:
        return False
    return True


#: JSBSim's MIL-spec Dryden turbulence (turb-type 3) at "moderate" (severity 4, W20 30 kt).
TURBULENCE = {'atmosphere/turb-type': 3, 'atmosphere/turbulence/milspec/severity': 4,
              'atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps': 50.0}


def steps_per_second(repeats: int = 7) -> dict:
    """``jsbsim_steps_per_s`` and ``jsbsim_steps_per_s_turbulence`` (medians over ``repeats``
    runs, still air and moderate MIL-spec turbulence) and ``jsbsim_dt_s``."""
    still, dt = _rates(repeats, {})
    turbulent, _ = _rates(repeats, TURBULENCE)
    import jsbsim
    return {'jsbsim_steps_per_s': still, 'jsbsim_steps_per_s_turbulence': turbulent,
            'jsbsim_dt_s': dt, 'jsbsim_version': jsbsim.__version__, 'jsbsim_model': 'ah1s'}


def _rates(repeats: int, properties: dict) -> tuple:
    """Median steps per second of the AH-1S run with these properties set, and its step."""
    import jsbsim
    jsbsim.FGJSBBase().debug_lvl = 0     # no start-up banner on stdout (it would break --json)
    fdm = jsbsim.FGFDMExec(None)
    fdm.load_model('ah1s')
    fdm['ic/h-agl-ft'] = 1000.0
    fdm['ic/vc-kts'] = 60.0
    for name, value in properties.items():
        fdm[name] = value
    dt = fdm.get_delta_t()
    steps = int(round(FLIGHT_SECONDS / dt))
    rates = []
    for _ in range(repeats):
        fdm.run_ic()
        start = time.perf_counter()
        for _ in range(steps):
            fdm.run()
        rates.append(steps / (time.perf_counter() - start))
    return statistics.median(rates), dt

