"""The package layout as a contract: declared dependencies, ROS-free cores, tools apart.

* every package.xml lists exactly the packages its Python code imports (exec_depend);
* every ROS-free package and subpackage imports whole in an interpreter where rclpy
  cannot be imported;
* nothing outside heli_tools imports heli_tools;
* the executables and the installed config a full install relies on are there.
"""
import ast
import subprocess
import sys
import xml.etree.ElementTree as ET

import pytest

from conftest import INSTALL, ROOT, executable

SRC = ROOT / 'src'
PYTHON_PACKAGES = sorted(p.parent.name for p in SRC.glob('*/setup.py'))
#: rosdep keys of the third-party modules the code imports.
ROSDEP_KEYS = {'numpy': 'python3-numpy', 'scipy': 'python3-scipy', 'yaml': 'python3-yaml',
               'matplotlib': 'python3-matplotlib', 'numba': 'python3-numba',
               'rosbags': 'python3-rosbags-pip', 'control': 'python3-control-pip',
               'pymap3d': 'python3-pymap3d', 'ppigrf': 'python3-ppigrf-pip',
               'allantools': 'python3-allantools-pip', 'distributed': 'python3-distributed-pip',
               'pyarrow': 'python3-pyarrow-pip', 'tqdm': 'python3-tqdm',
               'gymnasium': 'python3-gymnasium-pip', 'pyulog': 'python3-pyulog-pip',
               'pymavlink': 'python3-pymavlink-pip', 'foxglove': 'python3-foxglove-sdk-pip',
               'websockets': 'python3-websockets'}
#: Imports that are optional by design, with the reason; not declared.
OPTIONAL = {'heli_tools': {'jsbsim', 'rotorpy', 'torch'},   # benchmark-only extra
            'heli_gym': {'stable_baselines3', 'torch'}}   # training extra (requirements-train.txt)
#: Subpackages that hold the rclpy nodes; everything else must import without rclpy.
ROS_SUBPACKAGE = 'ros'


def _imports(package: str) -> set:
    """Top-level names of every module imported anywhere in ``package``'s code."""
    names = set()
    for path in (SRC / package / package).rglob('*.py'):
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                names |= {alias.name.split('.')[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                names.add(node.module.split('.')[0])
    return {n for n in names if n not in sys.stdlib_module_names and n not in ('__future__', package)}


def _declared(package: str) -> set:
    root = ET.parse(SRC / package / 'package.xml').getroot()
    return {e.text for e in root.iter('exec_depend')}


@pytest.mark.parametrize('package', PYTHON_PACKAGES)
def test_package_xml_lists_exactly_what_the_code_imports(package):
    imported = _imports(package) - OPTIONAL.get(package, set())
    assert _declared(package) == {ROSDEP_KEYS.get(name, name) for name in imported}


def _modules(package: str) -> list:
    """Dotted names of every module of ``package`` outside its ros/ subpackage."""
    base = SRC / package
    return sorted('.'.join(p.relative_to(base).with_suffix('').parts).removesuffix('.__init__')
                  for p in (base / package).rglob('*.py')
                  if ROS_SUBPACKAGE not in p.relative_to(base / package).parts[:-1])


BLOCK_RCLPY = '''
import importlib, sys
class NoRclpy:
    def find_spec(self, name, path=None, target=None):
        if name == 'rclpy' or name.startswith('rclpy.'):
            raise ImportError('rclpy is blocked: this module must not need it')
sys.meta_path.insert(0, NoRclpy())
for name in sys.argv[1:]:
    importlib.import_module(name)
assert not [m for m in sys.modules if m.startswith('rclpy')]
'''


@pytest.mark.parametrize('package', [p for p in PYTHON_PACKAGES if p != 'heli_ros'])
def test_ros_free_parts_import_without_rclpy(package):
    modules = _modules(package)
    run = subprocess.run([sys.executable, '-c', BLOCK_RCLPY, *modules], capture_output=True,
                         text=True, timeout=120)
    assert run.returncode == 0, run.stderr


@pytest.mark.parametrize('package', [p for p in PYTHON_PACKAGES if p != 'heli_tools'])
def test_nothing_at_run_time_imports_the_tools(package):
    assert 'heli_tools' not in _imports(package)


@pytest.mark.parametrize('package, name', [
    ('heli_dynamics', 'sim'), ('heli_linearizer', 'linearizer'),
    ('heli_linearizer', 'modal_report'), ('heli_control', 'hover_hold'),
    ('heli_control', 'pattern'), ('heli_tools', 'heli'),
])
def test_the_contract_executables_are_installed(package, name):
    assert executable(package, name).stat().st_mode & 0o111


def test_the_node_config_is_installed_to_share():
    import yaml
    installed = INSTALL / 'heli_dynamics' / 'share' / 'heli_dynamics' / 'config' / 'sim.yaml'
    assert installed.read_text() == (SRC / 'heli_dynamics' / 'config' / 'sim.yaml').read_text()
    nodes = yaml.safe_load(installed.read_text())
    # keys for any namespace (rcl's /** wildcard), so many vehicles share the file
    assert {'/**/sim', '/**/linearizer', '/**/modal_report', '/**/hover_hold'} <= set(nodes)


def test_the_launch_files_and_rviz_config_are_installed_to_share():
    for package, name in (('heli_dynamics', 'launch/sim.launch.py'),
                          ('heli_control', 'launch/hover_hold.launch.py'),
                          ('heli_dynamics', 'rviz/heli.rviz')):
        installed = INSTALL / package / 'share' / package / name
        assert installed.read_text() == (SRC / package / name).read_text()
