"""The navigation filter's compiled kernels (heli_navigation.kernels) against their plain
Python reference (HELI_JIT=0, in a child process), on random states, samples and
measurements: equal to 1e-12 relative (the compiler's reassociation of sums is the only
allowed difference, as tests/model/test_jit.py allows the model's)."""
import json
import os
import subprocess
import sys

import numpy as np

from heli_dynamics import jit

SCRIPT = r'''
import json
import numpy as np
from heli_dynamics import jit
from heli_navigation.kernels import inject, predict, scalar_update
rng = np.random.default_rng(3)
out = {'enabled': jit.ENABLED, 'states': []}
for _ in range(50):
    position, velocity = rng.normal(size=3) * 10, rng.normal(size=3)
    attitude = rng.normal(size=4)
    attitude /= np.linalg.norm(attitude)
    a = rng.normal(size=(15, 15)) * 0.1
    covariance = a @ a.T + np.eye(15) * 1e-3
    bg, ba = rng.normal(size=3) * 1e-3, rng.normal(size=3) * 0.1
    predict(position, velocity, attitude, covariance, rng.normal(size=3), rng.normal(size=3)
            + [0, 0, -9.8], 0.01, 9.80665, np.array([2e-3, 2e-4, 4e-5, 6e-3]))
    row = np.zeros(15)
    row[rng.integers(15)] = 1.0
    error = scalar_update(covariance, row, float(rng.normal()), 0.5)
    inject(position, velocity, attitude, bg, ba, error)
    out['states'].append(np.concatenate([position, velocity, attitude, bg, ba,
                                         covariance.ravel()]).tolist())
print(json.dumps(out))
'''


def _run(env) -> dict:
    done = subprocess.run([sys.executable, '-c', SCRIPT], capture_output=True, text=True,
                          env=env, timeout=300, check=True)
    return json.loads(done.stdout)


def test_the_compiled_kernels_equal_the_python_reference():
    compiled = _run(os.environ.copy())
    reference = _run({**os.environ, 'HELI_JIT': '0'})
    assert compiled['enabled'] == jit.ENABLED and not reference['enabled']
    a, b = np.array(compiled['states']), np.array(reference['states'])
    assert np.allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(b).max())
