"""Install heli_ros: the rclpy helpers every node package shares."""
from setuptools import find_packages, setup

PACKAGE = 'heli_ros'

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
    description='Shared node entry point and parameter helpers of the heli suite.',
    license='Apache-2.0',
)
