from setuptools import find_packages, setup

package_name = 'pneuservo_design'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', ['../config/design.yaml']),
    ],
    install_requires=['setuptools'],
    zip_safe=False,
    maintainer='pneuservo developers',
    maintainer_email='dev@pneuservo.invalid',
    description='Robust H-infinity/QFT control design for pneumatic servo actuators (pure Python).',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'pneuservo-design = pneuservo_design.cli.design:main',
            'pneuservo-mc = pneuservo_design.cli.mc:main',
        ],
    },
)
