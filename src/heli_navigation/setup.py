"""Install heli_navigation: the navigation filter (an error-state EKF, ROS-free) and its
``estimator`` node."""
from setuptools import find_packages, setup

PACKAGE = 'heli_navigation'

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
    description='The navigation filter: an error-state EKF over position, velocity, '
                'attitude and the IMU biases, and the estimator node on the sensor topics.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'estimator = heli_navigation.ros.estimator_node:main',
        ],
    },
)
