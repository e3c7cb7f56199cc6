"""Install heli_gym: Gymnasium environments of the X-Cell (ROS-free)."""
from setuptools import find_packages, setup

PACKAGE = 'heli_gym'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='heli suite team',
    maintainer_email='heli@example.com',
    description='Gymnasium environments of the X-Cell 60: hover and setpoint tasks, batched.',
    license='Apache-2.0',
)
