"""The compiled hot path (numba) against the plain Python reference (HELI_JIT=0).

The same functions run twice: compiled in this process, interpreted in a child process
started with HELI_JIT=0. On random states and inputs across the flight envelope both
derivative layouts must agree to 1e-12 relative (floating-point reassociation by the
compiler is the only allowed difference; 1e-12 leaves four orders above double rounding).
"""
import json
import os
import subprocess
import sys

import numpy as np
import pytest

from heli_dynamics import jit

SCRIPT = r'''
import json, sys
import numpy as np
from heli_dynamics import jit
from heli_dynamics.model import XCellModel
from heli_dynamics.params import load_params
out = {'enabled': jit.ENABLED}
for governor in (False, True):
    model = XCellModel(load_params('gavrilets', governor=governor))
    rng = np.random.default_rng(8)
    n = model.n_states
    euler, quaternion = [], []
    for _ in range(200):
        x = np.zeros(n)
        x[0:3] = rng.uniform(-15.0, 15.0, 3)
        x[3:6] = rng.uniform(-2.0, 2.0, 3)
        x[6:9] = rng.uniform(-0.8, 0.8, 3)
        x[9:11] = rng.uniform(-0.1, 0.1, 2)
        x[11:14] = rng.uniform(-50.0, 50.0, 3)
        if governor:
            x[14:16] = (rng.uniform(140.0, 190.0), rng.uniform(-2.0, 2.0))
        u = rng.uniform(-1.0, 1.0, 4) * np.array(model.input_limits)
        q = np.concatenate([x[:6], rng.normal(size=4), x[9:]])
        q[6:10] /= np.linalg.norm(q[6:10])
        euler.append(model.derivatives(x, u).tolist())
        quaternion.append(model.derivatives_quaternion(q, u).tolist())
    out[f'euler {governor}'], out[f'quaternion {governor}'] = euler, quaternion
print(json.dumps(out))
'''


def _run(env_jit: str) -> dict:
    env = dict(os.environ, HELI_JIT=env_jit)
    done = subprocess.run([sys.executable, '-c', SCRIPT], capture_output=True, text=True,
                          env=env, timeout=300)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout)


@pytest.mark.skipif(not jit.ENABLED, reason='numba not installed or HELI_JIT=0')
def test_compiled_model_matches_the_python_reference():
    compiled, reference = _run('1'), _run('0')
    assert compiled['enabled'] and not reference['enabled']
    for key in (k for k in reference if k != 'enabled'):
        a, b = np.array(compiled[key]), np.array(reference[key])
        assert np.all(np.isfinite(b))
        # relative to each entry, floored at 1e-3 of the row's largest: an entry that is
        # zero up to rounding in the reference cannot carry a relative error
        scale = np.max(np.abs(b), axis=-1, keepdims=True)
        worst = np.max(np.abs(a - b) / np.maximum(np.abs(b), 1e-3 * scale))
        assert worst <= 1e-12, f'{key}: largest relative difference {worst:.3g}'


def test_the_model_functions_are_compiled_when_enabled():
    from heli_dynamics.model import quaternion_derivatives
    assert hasattr(quaternion_derivatives, 'py_func') == jit.ENABLED
