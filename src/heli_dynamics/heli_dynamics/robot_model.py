"""The X-Cell 60 as a robot model: its fixed frames and a URDF, both from the parameter
set (ROS-free). The one source of truth of the frames /tf_static carries and the URDF
describes is :func:`fixed_frames`.

Frames follow REP 103: ``base_link`` is FLU at the CG. The sensors sit at the CG (no
lever arms are modelled; docs/sensors.md), the rotor hubs where the model puts them:
the main hub h_mr above the CG, the tail hub l_tr behind and h_tr above it. Visual
shapes other than the rotor discs are sized by eye from the X-Cell's photographs (they
only draw the vehicle); the inertial is the parameter set's mass and inertia at the CG.
"""
from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

from .params import HeliParams

#: The sensors' mount frames (child frames of base_link, at the CG, FLU).
SENSOR_FRAMES = ('imu_link', 'gps_link', 'baro_link', 'mag_link', 'altimeter_link')
#: Rotor disc thickness drawn [m].
DISC_THICKNESS = 0.01


@dataclass(frozen=True)
class FixedFrame:
    """A frame fixed to ``parent``: translation [m] and rotation (roll, pitch, yaw) [rad]."""

    parent: str
    child: str
    xyz: tuple
    rpy: tuple = (0.0, 0.0, 0.0)

    def quaternion(self) -> tuple:
        """The rotation as a quaternion (x, y, z, w), as geometry_msgs writes it."""
        return quaternion_from_rpy(*self.rpy)


def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> tuple:
    """The quaternion (x, y, z, w) of URDF's fixed-axis roll, pitch, yaw [rad]."""
    r, p, y = 0.5 * roll, 0.5 * pitch, 0.5 * yaw
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p),
                              math.cos(y), math.sin(y))
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


def fixed_frames(params: HeliParams, prefix: str = '') -> list[FixedFrame]:
    """The frames fixed to ``prefix`` + base_link: the sensors' and the two rotor hubs
    (the tail hub's frame has its z axis along the tail rotor's shaft, to the left)."""
    base = prefix + 'base_link'
    frames = [FixedFrame(base, prefix + name, (0.0, 0.0, 0.0)) for name in SENSOR_FRAMES]
    frames.append(FixedFrame(base, prefix + 'main_rotor_hub', (0.0, 0.0, params.h_mr)))
    frames.append(FixedFrame(base, prefix + 'tail_rotor_hub', (-params.l_tr, 0.0, params.h_tr),
                             (-0.5 * math.pi, 0.0, 0.0)))
    return frames


def _number(value) -> str:
    """The shortest text that reads back as the same float."""
    return repr(float(value))


def _text(values) -> str:
    return ' '.join(_number(v) for v in values)


def _visual(link, shape: str, size, xyz=(0.0, 0.0, 0.0), rpy=(0.0, 0.0, 0.0), color='grey'):
    visual = ET.SubElement(link, 'visual')
    ET.SubElement(visual, 'origin', xyz=_text(xyz), rpy=_text(rpy))
    geometry = ET.SubElement(visual, 'geometry')
    if shape == 'box':
        ET.SubElement(geometry, 'box', size=_text(size))
    else:
        radius, length = size
        ET.SubElement(geometry, 'cylinder', radius=_number(radius), length=_number(length))
    ET.SubElement(visual, 'material', name=color)


def urdf(params: HeliParams, prefix: str = '') -> str:
    """The URDF of the X-Cell 60 with frame names prefixed by ``prefix``."""
    robot = ET.Element('robot', name=f'{prefix}xcell60'.replace('/', '_'))
    for name, rgba in (('grey', '0.6 0.6 0.6 1'), ('canopy', '0.1 0.3 0.8 0.8'),
                       ('rotor', '0.2 0.2 0.2 0.3')):
        ET.SubElement(ET.SubElement(robot, 'material', name=name), 'color', rgba=rgba)
    base = ET.SubElement(robot, 'link', name=prefix + 'base_link')
    inertial = ET.SubElement(base, 'inertial')
    ET.SubElement(inertial, 'origin', xyz='0 0 0', rpy='0 0 0')
    ET.SubElement(inertial, 'mass', value=_number(params.m))
    # FRD -> FLU keeps the diagonal; the parameter sets have no products of inertia
    ET.SubElement(inertial, 'inertia', ixx=_number(params.I_xx), iyy=_number(params.I_yy),
                  izz=_number(params.I_zz), ixy='0', ixz='0', iyz='0')
    _visual(base, 'box', (0.45, 0.16, 0.22), (0.05, 0.0, 0.0))                 # fuselage
    _visual(base, 'box', (0.2, 0.14, 0.12), (0.22, 0.0, 0.1), color='canopy')   # canopy
    _visual(base, 'cylinder', (0.02, params.l_tr), (-0.5 * params.l_tr, 0.0, params.h_tr),
            (0.0, 0.5 * math.pi, 0.0))                                           # tail boom
    _visual(base, 'box', (0.12, 0.25, 0.005), (-params.l_ht, 0.0, params.h_tr))  # horizontal fin
    _visual(base, 'box', (0.12, 0.005, 0.15), (-params.l_tr + 0.05, 0.0, params.h_tr))  # vertical fin
    for side in (-1.0, 1.0):                                                     # skids
        _visual(base, 'cylinder', (0.008, 0.5), (0.0, side * 0.12, -0.2), (0.0, 0.5 * math.pi, 0.0))
    discs = {prefix + 'main_rotor_hub': params.R_mr, prefix + 'tail_rotor_hub': params.R_tr}
    for frame in fixed_frames(params, prefix):
        link = ET.SubElement(robot, 'link', name=frame.child)
        if frame.child in discs:
            _visual(link, 'cylinder', (discs[frame.child], DISC_THICKNESS), color='rotor')
        joint = ET.SubElement(robot, 'joint', name=f'{frame.child}_joint', type='fixed')
        ET.SubElement(joint, 'parent', link=frame.parent)
        ET.SubElement(joint, 'child', link=frame.child)
        ET.SubElement(joint, 'origin', xyz=_text(frame.xyz), rpy=_text(frame.rpy))
    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding='unicode') + '\n'


def tip_path_plane(a1s: float, b1s: float) -> tuple:
    """Orientation (x, y, z, w) in the main hub's FLU frame of the tip-path plane tilted aft
    by a1s and to the right by b1s [rad] (the model's flapping states)."""
    return quaternion_from_rpy(b1s, -a1s, 0.0)
