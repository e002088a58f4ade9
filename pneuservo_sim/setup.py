from glob import glob

from setuptools import find_packages, setup

package_name = 'pneuservo_sim'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', ['../config/plant.yaml', '../config/montecarlo.yaml']),
        ('share/' + package_name + '/config/controllers', glob('../config/controllers/*.yaml')),
        ('share/' + package_name + '/config/scenarios', glob('../config/scenarios/*.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='pneuservo developers',
    maintainer_email='dev@pneuservo.invalid',
    description='The pneumatic servo loop without ROS: cylinder model, discrete control law, loop cores, '
                'offline closed loop, bag reading and run metrics (pure Python).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'pneuservo-sim = pneuservo_sim.loop.cli:main',
        ],
    },
)
