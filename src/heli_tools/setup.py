"""Install heli_tools: the heli command, reports, plots, benchmarks and offline validation."""
from setuptools import find_packages, setup

PACKAGE = 'heli_tools'

setup(
    name=PACKAGE,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + PACKAGE]),
        ('share/' + PACKAGE, ['package.xml']),
        ('share/' + PACKAGE + '/config', ['config/campaign-hover.yaml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='heli suite team',
    maintainer_email='heli@example.com',
    description='The heli command-line tool, reports, plots, benchmarks and validation.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'heli = heli_tools.cli:main',
        ],
    },
)
