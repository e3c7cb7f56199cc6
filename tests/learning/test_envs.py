"""The Gymnasium environments (heli_gym): Gymnasium's checker, seeds that repeat bit for
bit, the batched env equal to single envs step for step, the reward and the crash, and
bad input refused with its reason."""
import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings
from hypothesis import strategies as st

import heli_gym  # noqa: F401  (registers the ids)
from heli_control.observation import relative_attitude
from heli_gym.config import make_config
from heli_gym.episodes import Episodes

IDS = ('heli_gym/Hover-v0', 'heli_gym/Setpoint-v0', 'heli_gym/Track-v0')
#: Short episodes in moderate turbulence with servos: every test meets an episode's end.
SHORT = {'episode_seconds': 1.0, 'turbulence': 'moderate', 'setpoint_interval': 0.3}


@pytest.mark.parametrize('env_id', IDS)
def test_gymnasiums_checker_passes(env_id):
    env = gym.make(env_id)
    check_env(env.unwrapped)
    env.close()


def _fly(env, seed, actions):
    """Observations and rewards of ``actions`` from reset(seed), reset again at an end."""
    obs, _ = env.reset(seed=seed)
    rows = [obs]
    for a in actions:
        obs, reward, terminated, truncated, _ = env.step(a)
        rows.append(np.append(obs, reward))
        if terminated or truncated:
            obs, _ = env.reset()
            rows.append(obs)
    return rows


def _actions(steps, seed):
    return np.random.default_rng(seed).uniform(-0.05, 0.05, (steps, 4)).astype(np.float32)


@pytest.mark.parametrize('env_id', IDS)
def test_a_seed_repeats_the_episode_bit_for_bit(env_id):
    actions = _actions(120, 1)
    one = _fly(gym.make(env_id, **SHORT), 7, actions)
    two = _fly(gym.make(env_id, **SHORT), 7, actions)
    other = _fly(gym.make(env_id, **SHORT), 8, actions)
    assert all(np.array_equal(a, b) for a, b in zip(one, two))
    assert not np.array_equal(one[1], other[1])   # another seed, another start


@pytest.mark.parametrize('env_id', IDS)
def test_the_batched_env_flies_as_single_envs_step_for_step(env_id):
    # each vehicle of the batch flies the compiled vehicle step with its own seed,
    # turbulence and episodes (SAME_STEP autoreset); equal to single envs with the same
    # seeds, bit for bit, through three episode ends each (1-s episodes, 120 steps)
    n, steps = 3, 120
    actions = np.stack([_actions(steps, 10 + i) for i in range(n)], axis=1)
    vec = gym.make_vec(env_id, num_envs=n, vectorization_mode='vector_entry_point', **SHORT)
    obs, _ = vec.reset(seed=[20 + i for i in range(n)])
    batched = [[obs[i]] for i in range(n)]
    for k in range(steps):
        obs, rewards, terminated, truncated, infos = vec.step(actions[k])
        for i in range(n):
            if terminated[i] or truncated[i]:
                batched[i].append(np.append(infos['final_obs'][i], rewards[i]))
                batched[i].append(obs[i])
            else:
                batched[i].append(np.append(obs[i], rewards[i]))
    for i in range(n):
        single = _fly(gym.make(env_id, **SHORT), 20 + i, actions[:, i])
        assert len(single) == len(batched[i]) > steps + 2
        assert all(np.array_equal(a, b) for a, b in zip(single, batched[i])), i


def test_the_reward_is_the_classic_hovering_reward():
    # at the start (seeded offsets 0.5 m, 0.2 m/s): minus the weighted squared errors,
    # scaled from the classic 0.1-s step to the 50-Hz control step (a fifth)
    env = gym.make('heli_gym/Hover-v0', weight_rates=2.0)
    obs, _ = env.reset(seed=3)
    zero = np.zeros(4, dtype=np.float32)
    obs, reward, terminated, truncated, _ = env.step(zero)
    expected = -0.2 * (np.sum(obs[0:3].astype(float) ** 2) + np.sum(obs[3:6].astype(float) ** 2)
                       + 2.0 * np.sum(obs[6:9].astype(float) ** 2)
                       + np.sum(obs[10:13].astype(float) ** 2))
    # the observation is float32 (7 digits); the reward is computed in float64
    assert reward == pytest.approx(expected, rel=1e-5)
    assert not terminated and not truncated and reward < 0.0


def test_a_crash_ends_the_episode_with_the_worst_reward_for_the_steps_left():
    env = gym.make('heli_gym/Hover-v0', episode_seconds=10.0)
    env.reset(seed=0)
    config = env.unwrapped.config
    full = np.array([1.0, 1.0, 1.0, 1.0], dtype=np.float32)     # every stick at its stop
    for k in range(1, config.episode_steps + 1):  # noqa: B007 - k is the crash step
        _, reward, terminated, truncated, _ = env.step(full)
        if terminated:
            break
    assert terminated and not truncated and k < 100, 'full sticks crash within 2 s'
    worst = 0.2 * (20.0 ** 2 + 10.0 ** 2 + (4 * math.pi) ** 2 + math.sin(math.radians(15.0)) ** 2)
    assert reward == pytest.approx(-worst * (config.episode_steps - k + 1), rel=1e-12)


@pytest.mark.parametrize('heading', [0.3, -2.0, 3.0, -3.1])
def test_the_relative_attitude_is_level_at_the_target_heading(heading):
    level = (math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2))
    np.testing.assert_allclose(relative_attitude(*level, heading), (1, 0, 0, 0), atol=1e-15)
    # and a quarter turn past it is a quarter turn about z (w >= 0 either way)
    turned = (math.cos(heading / 2 + math.pi / 4), 0.0, 0.0, math.sin(heading / 2 + math.pi / 4))
    np.testing.assert_allclose(relative_attitude(*turned, heading),
                               (math.sqrt(0.5), 0, 0, math.sqrt(0.5)), atol=1e-15)


@pytest.mark.parametrize('action, says', [
    ([math.nan, 0, 0, 0], 'finite'), ([0, 0, 0, 1.5], '[-1, 1]'), ([0, 0, 0], '1 x 4'),
    (['a', 0, 0, 0], '1 x 4')])
def test_a_bad_action_is_refused_with_the_reason(action, says):
    env = gym.make('heli_gym/Hover-v0')
    env.reset(seed=0)
    with pytest.raises(ValueError) as err:
        env.unwrapped.step(np.array(action, dtype=object))
    assert says in str(err.value)


@pytest.mark.parametrize('options, says', [
    ({'tsak': 'hover'}, "unknown option 'tsak'"), ({'task': 'loop'}, 'task must be'),
    ({'turbulence': 'strong'}, 'turbulence must be'), ({'control_rate': 30.0}, 'must divide'),
    ({'altitude': math.nan}, 'altitude'), ({'servos': 'yes'}, 'servos'),
    ({'wind_speed': 1e9}, 'wind_speed'), ({'episode_seconds': True}, 'episode_seconds'),
    # issue 40's options
    ({'observation': 'kalman'}, 'observation must be'), ({'sensor_noise': 'no'}, 'sensor_noise'),
    ({'gps_outage_start': math.inf}, 'gps_outage_start'),
    ({'gps_outage_seconds': -1.0}, 'gps_outage_seconds')])
def test_a_bad_option_is_refused_with_the_reason(options, says):
    with pytest.raises(ValueError) as err:
        make_config(**options)
    assert says in str(err.value)


@settings(max_examples=50, deadline=None)
@given(st.dictionaries(st.sampled_from(['altitude', 'wind_speed', 'control_rate', 'crash_rate',
                                        'gps_outage_start', 'gps_outage_seconds']),
                       st.floats(allow_nan=True, allow_infinity=True) | st.integers() | st.text(max_size=5),
                       max_size=3))
def test_any_option_value_is_taken_or_refused_with_a_value_error(options):
    try:
        config = make_config(**options)
    except ValueError:
        return
    assert all(math.isfinite(getattr(config, k)) for k in options)


def test_the_track_target_flies_its_legs_at_the_track_speed():
    # the target's path length grows by track_speed per second, its velocity is along the
    # path, its heading along the leg, and it stops at the last point
    config = make_config(task='track', track_speed=4.0, track_legs=3, track_leg_length=5.0)
    trim = np.zeros(17)
    trim[6], trim[14] = 1.0, -10.0          # level, north, 10 m up
    episodes = Episodes(config, 2, trim)
    for i in range(2):
        episodes.begin(i, 40 + i)
    total = episodes._lengths.sum(axis=1)
    path, last = np.zeros(2), episodes.targets.copy()
    dt = 1.0 / config.control_rate
    for _ in range(int(total.max() / (4.0 * dt)) + 20):
        episodes.next_targets()
        moved = np.linalg.norm(episodes.targets - last, axis=1)
        path += moved
        last = episodes.targets.copy()
        flying = np.linalg.norm(episodes.velocities, axis=1) > 0
        assert np.all(moved[flying] <= 4.0 * dt + 1e-12)
        heading = np.arctan2(episodes.velocities[flying, 1], episodes.velocities[flying, 0])
        np.testing.assert_allclose(np.cos(episodes.headings[flying] - heading), 1.0, atol=1e-12)
    # the corners cut each leg's last step short, by at most a step each
    assert np.all(np.abs(path - total) <= 3 * 4.0 * dt)
    assert np.all(np.linalg.norm(episodes.velocities, axis=1) == 0.0)
    ends = episodes._starts[:, -1] + episodes._legs[:, -1] * episodes._lengths[:, -1:]
    np.testing.assert_allclose(episodes.targets, ends, atol=1e-12)


def test_rgb_array_draws_the_track_and_the_attitude():
    env = gym.make('heli_gym/Hover-v0', render_mode='rgb_array')
    env.reset(seed=1)
    level = env.render()
    assert level.shape == (96, 192, 3) and level.dtype == np.uint8
    # level flight: the horizon splits the attitude panel through its middle
    sky, ground = level[10, 144], level[86, 144]
    assert tuple(sky) != tuple(ground)
    # a hard left roll input tilts the horizon: the panel's left and right columns differ
    for _ in range(40):
        env.step(np.array([0.0, 0.0, -1.0, 0.0], dtype=np.float32))
    rolled = env.render()
    assert not np.array_equal(rolled[:, 96:], level[:, 96:])
    assert not np.array_equal(rolled[:, :96], level[:, :96])     # the trail moved
    plain = gym.make('heli_gym/Hover-v0')
    plain.reset(seed=1)
    assert plain.render() is None
    from heli_gym.env import HeliEnv
    with pytest.raises(ValueError, match='render_mode'):
        HeliEnv(render_mode='ansi')


@pytest.mark.parametrize('num_envs', [0, -3, 10**9, 2.5, True, 'four', None])
def test_a_bad_batch_size_is_refused_with_the_reason(num_envs):
    from heli_gym.vector import HeliVectorEnv
    with pytest.raises(ValueError, match='num_envs must be an integer'):
        HeliVectorEnv(num_envs)


def test_bad_reset_arguments_are_refused_with_the_reason():
    from heli_gym.vector import HeliVectorEnv
    vec = HeliVectorEnv(2)
    with pytest.raises(ValueError, match='one seed per env'):
        vec.reset(seed=[1, 2, 3])
    with pytest.raises(ValueError, match='reset takes no options'):
        vec.reset(seed=0, options={'altitude': 5.0})


# issue 38: a refused seed left a made env broken for good; the spec had no episode limit

_BAD_SEEDS = (-1, [1, 2], 1.5, '3', True, 2**64, np.float64(2.0))


@pytest.mark.parametrize('seed', _BAD_SEEDS, ids=repr)
def test_a_refused_seed_leaves_the_env_as_it_was(seed):
    env = gym.make("heli_gym/Hover-v0")   # as users make it
    with pytest.raises(ValueError, match='a seed is an integer'):
        env.reset(seed=seed)
    obs, _ = env.reset(seed=0)
    after = env.step(np.zeros(4, dtype=np.float32))
    fresh = gym.make('heli_gym/Hover-v0')
    assert np.array_equal(obs, fresh.reset(seed=0)[0])
    assert np.array_equal(after[0], fresh.step(np.zeros(4, dtype=np.float32))[0])


def test_numpy_integer_seeds_are_seeds():
    env = gym.make('heli_gym/Hover-v0')
    assert np.array_equal(env.reset(seed=np.int64(5))[0], env.reset(seed=5)[0])
    vec = gym.make_vec('heli_gym/Hover-v0', num_envs=2, vectorization_mode='vector_entry_point')
    assert np.array_equal(vec.reset(seed=np.uint32(7))[0], vec.reset(seed=[7, 8])[0])
    with pytest.raises(ValueError, match='a seed is an integer'):
        vec.reset(seed=[1, -2])


@settings(max_examples=40, deadline=None)
@given(seed=st.one_of(st.none(), st.integers(-2**70, 2**70), st.floats(), st.text(max_size=3),
                      st.booleans(), st.lists(st.integers(0, 9), max_size=3)))
def test_any_seed_resets_or_is_refused_and_the_env_still_flies(seed):
    env = gym.make('heli_gym/Hover-v0')
    try:
        env.reset(seed=seed)
    except ValueError:
        env.reset(seed=1)
    obs = env.step(np.zeros(4, dtype=np.float32))[0]
    assert np.all(np.isfinite(obs))


@pytest.mark.parametrize('env_id', IDS)
def test_the_spec_says_the_episode_length(env_id):
    # before: max_episode_steps None, though the env truncates itself at 1500 steps
    assert gym.make(env_id).spec.max_episode_steps == 1500
    env = gym.make(env_id, episode_seconds=2.0, control_rate=25.0)
    assert env.spec.max_episode_steps == 50
    env.reset(seed=0)
    ends = [env.step(np.zeros(4, dtype=np.float32))[3] for _ in range(50)]
    assert ends == [False] * 49 + [True]   # the env's own truncation, at the spec's length
    vec = gym.make_vec(env_id, num_envs=2, vectorization_mode='vector_entry_point', **SHORT)
    assert vec.spec.max_episode_steps == 50
    with pytest.raises(ValueError, match='max_episode_steps 70 is not the episode'):
        gym.make_vec(env_id, num_envs=2, vectorization_mode='vector_entry_point',
                     max_episode_steps=70, **SHORT)
