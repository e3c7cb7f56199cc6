"""The robot model: the URDF parses (yourdfpy), carries the parameter set's mass and
inertia and the same fixed frames as /tf_static; the tip-path plane's tilt."""
import io
import math

import numpy as np
import pytest
import yourdfpy
from scipy.spatial.transform import Rotation

from heli_dynamics.params import load_params
from heli_dynamics.robot_model import SENSOR_FRAMES, fixed_frames, tip_path_plane, urdf


@pytest.fixture(scope='module', params=['gavrilets', 'paper'])
def params(request):
    return load_params(request.param)


def _load(text):
    return yourdfpy.URDF.load(io.StringIO(text), load_meshes=False, build_scene_graph=True)


def test_urdf_parses_with_the_parameter_sets_inertial(params):
    robot = _load(urdf(params))
    base = robot.link_map['base_link']
    assert base.inertial.mass == pytest.approx(params.m, rel=1e-9)
    np.testing.assert_allclose(base.inertial.inertia,
                               np.diag([params.I_xx, params.I_yy, params.I_zz]), rtol=1e-9)
    # the whole mass is the base link's: the other links draw or name frames only
    assert sum(link.inertial.mass for link in robot.robot.links if link.inertial) == \
        pytest.approx(params.m, rel=1e-9)


def test_urdf_frames_are_the_fixed_frames(params):
    robot = _load(urdf(params, prefix='heli2/'))
    frames = fixed_frames(params, prefix='heli2/')
    assert {f.child for f in frames} == {f'heli2/{n}' for n in SENSOR_FRAMES} | {
        'heli2/main_rotor_hub', 'heli2/tail_rotor_hub'}
    for frame in frames:
        transform = robot.get_transform(frame.child, frame.parent)
        np.testing.assert_allclose(transform[:3, 3], frame.xyz, atol=1e-9)
        x, y, z, w = frame.quaternion()
        np.testing.assert_allclose(transform[:3, :3], Rotation.from_quat([x, y, z, w]).as_matrix(),
                                   atol=1e-9)
    hub = robot.get_transform('heli2/main_rotor_hub', 'heli2/base_link')
    assert hub[2, 3] == pytest.approx(params.h_mr)          # h_mr above the CG (FLU z up)
    tail = robot.get_transform('heli2/tail_rotor_hub', 'heli2/base_link')
    assert tail[0, 3] == pytest.approx(-params.l_tr)         # l_tr behind
    np.testing.assert_allclose(tail[:3, 2], [0.0, 1.0, 0.0], atol=1e-12)   # shaft to the left


def test_tip_path_plane_tilts_with_the_flapping():
    def normal(a1s, b1s):
        return Rotation.from_quat(tip_path_plane(a1s, b1s)).apply([0.0, 0.0, 1.0])
    np.testing.assert_allclose(normal(0.0, 0.0), [0.0, 0.0, 1.0], atol=1e-15)
    aft = normal(0.05, 0.0)      # a1s > 0: the disc tilts aft (FLU x negative)
    assert aft[0] == pytest.approx(-math.sin(0.05)) and abs(aft[1]) < 1e-15
    right = normal(0.0, 0.05)    # b1s > 0: to the right (FLU y negative)
    assert right[1] == pytest.approx(-math.sin(0.05)) and abs(right[0]) < 1e-15
