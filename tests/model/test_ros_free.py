"""The model and trim import and run without ROS (a fresh interpreter, no rclpy)."""
import subprocess
import sys

from conftest import ROOT

CODE = '''
import sys
sys.path.insert(0, {src!r})
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
from heli_dynamics.trim import find_trim
from heli_dynamics.condition import FlightCondition
assert find_trim(XCellModel(load_params()), FlightCondition.hover()).success
bad = [m for m in sys.modules if m.startswith(('rclpy', 'heli_msgs'))]
assert not bad, bad
'''


def test_model_needs_no_ros():
    code = CODE.format(src=str(ROOT / 'src' / 'heli_dynamics'))
    run = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
