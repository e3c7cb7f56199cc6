"""The policy file (heli_control.mlp): what heli train writes and the policy node flies,
checked as hostile input (issue 28)."""
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from heli_control import mlp
from heli_control.mlp import MlpPolicy


def _layers(widths=(13, 8, 4), seed=0):
    rng = np.random.default_rng(seed)
    return [(rng.normal(0, 0.3, (o, i)), rng.normal(0, 0.1, o))
            for i, o in zip(widths[:-1], widths[1:])]


def _save(path, layers=None, **changes):
    values = dict(layers=layers or _layers(), activation='tanh', obs_mean=np.zeros(13),
                  obs_std=np.ones(13), obs_clip=10.0, trim_inputs=np.array([0.1, 0.13, 0, 0]),
                  input_limits=np.array([0.183, 0.38, 0.096, 0.096]), control_rate=50.0,
                  altitude=10.0, provenance='a test')
    values.update(changes)
    mlp.save(path, **values)
    return path


def test_a_saved_policy_flies_its_numbers(tmp_path):
    layers = _layers()
    policy = MlpPolicy(_save(tmp_path / 'p.npz', layers))
    obs = np.linspace(-1, 1, 13)
    # the forward pass by hand: tanh hidden layer, linear output clipped to [-1, 1]
    hidden = np.tanh(layers[0][0].astype(np.float32) @ obs + layers[0][1])
    expected = np.clip(layers[1][0].astype(np.float32) @ hidden + layers[1][1], -1, 1)
    np.testing.assert_allclose(policy.act(obs), expected, rtol=1e-12)
    np.testing.assert_allclose(policy.sticks(np.ones(4)), policy.input_limits)
    np.testing.assert_allclose(policy.sticks(np.zeros(4)), policy.trim_inputs)


@pytest.mark.parametrize('changes, says', [
    (dict(layers=_layers((13, 8, 3))), 'must give 4 actions'),
    (dict(layers=_layers((12, 8, 4))), 'layer 0 must be'),
    (dict(layers=[(np.full((4, 13), np.nan), np.zeros(4))]), 'not finite'),
    (dict(layers=[(np.zeros((4, 13)), np.full(4, np.inf))]), 'not finite'),
    (dict(layers=_layers((13,) + (8,) * 9 + (4,))), 'more than 8 layers'),
    (dict(layers=_layers((13, 2000, 4))), 'at most 1024 wide'),
    (dict(activation='sigmoid'), 'activation'),
    (dict(obs_std=np.zeros(13)), 'obs_std must be positive'),
    (dict(obs_mean=np.zeros(12)), 'obs_mean must be 13'),
    (dict(obs_clip=np.nan), 'obs_clip'),
    (dict(control_rate=0.0), 'control_rate'),
    (dict(trim_inputs=np.array([1.0, 0, 0, 0])), 'hold trim_inputs'),
])
def test_a_policy_file_of_the_wrong_shape_or_numbers_is_refused(tmp_path, changes, says):
    with pytest.raises(ValueError, match=says):
        MlpPolicy(_save(tmp_path / 'p.npz', **changes))


def test_what_is_not_a_policy_file_is_refused_without_its_contents(tmp_path):
    secret = tmp_path / 'secret.txt'
    secret.write_text('password=hunter2\n')
    for path, says in ((secret, 'not a policy file'), (tmp_path / 'none.npz', 'cannot read'),
                       (tmp_path, 'not a policy file')):
        with pytest.raises(ValueError, match=says) as err:
            MlpPolicy(path)
        assert 'hunter2' not in str(err.value)
    objects = tmp_path / 'objects.npz'        # pickled objects are never loaded
    np.savez(objects, w0=np.array([object()], dtype=object))
    with pytest.raises(ValueError, match='not a policy file'):
        MlpPolicy(objects)
    missing = tmp_path / 'missing.npz'
    np.savez(missing, w0=np.zeros((4, 13)))
    with pytest.raises(ValueError, match='lacks'):
        MlpPolicy(missing)
    big = tmp_path / 'big.npz'
    with open(big, 'wb') as f:
        f.truncate(mlp.MAX_FILE_BYTES + 1)
    with pytest.raises(ValueError, match='bytes, more than'):
        MlpPolicy(big)


@settings(max_examples=40, deadline=None)
@given(st.binary(max_size=400))
def test_any_bytes_are_a_policy_or_refused_with_a_value_error(tmp_path_factory, data):
    path = tmp_path_factory.mktemp('bytes') / 'p.npz'
    path.write_bytes(data)
    with pytest.raises(ValueError):
        MlpPolicy(path)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-1e30, 1e30), min_size=13, max_size=13))
def test_any_finite_observation_gives_a_finite_action_within_the_space(tmp_path_factory, obs):
    policy = MlpPolicy(_save(tmp_path_factory.mktemp('p') / 'p.npz', activation='relu'))
    action = policy.act(np.array(obs))
    assert action.shape == (4,) and np.all(np.isfinite(action)) and np.all(np.abs(action) <= 1)
