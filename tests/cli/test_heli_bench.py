"""``heli bench --json`` carries the figures the performance issue names (contract keys)."""
import json
import math
import subprocess

from conftest import executable

KEYS = ('model_rhs_us', 'rk4_step_us', 'model_steps_per_s', 'jsbsim_steps_per_s',
        'jsbsim_step_ratio', 'trim_ms', 'linearize_ms', 'sweep_s', 'peak_rss_mb')


def test_bench_json_has_every_figure():
    from heli_tools.bench import linear as bench
    figures = bench.run(repeats=1)
    json.dumps(figures)                       # serializable as it is printed
    for key in KEYS:
        assert key in figures, key
    for key in KEYS:
        if key.startswith('jsbsim') and figures[key] is None:
            assert 'jsbsim_note' in figures  # the extra is not installed: said so
            continue
        assert math.isfinite(figures[key]) and figures[key] > 0, (key, figures[key])


def test_bench_command_offers_json_and_ros():
    done = subprocess.run([executable('heli_tools', 'heli'), 'bench', '--help'],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0 and '--json' in done.stdout and '--ros' in done.stdout


def test_bench_reports_the_navigation_filters_cost():
    """Issue 40: the filter's cost per IMU sample, and a flight flown on it."""
    from heli_tools.bench import navigation
    figures = navigation.run(repeats=1)
    for key in ('filter_imu_sample_us', 'filter_predict_us', 'navigated_flight_s'):
        assert math.isfinite(figures[key]) and figures[key] > 0, (key, figures[key])
    # the corrections come on top of the prediction every sample pays
    assert figures['filter_imu_sample_us'] > figures['filter_predict_us']
