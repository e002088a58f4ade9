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
        ('share/' + package_name + '/config', glob('../config/plant.yaml')),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='pneuservo developers',
    maintainer_email='dev@pneuservo.invalid',
    description='Nonlinear pneumatic servo cylinder model (pure Python).',
    license='Apache-2.0',
)
