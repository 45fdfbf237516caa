from setuptools import find_packages, setup

package_name = 'epuck_gym'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/epuck_gym']),
        ('share/epuck_gym', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description="Learning from experience in the e-puck simulator: the EpuckSeek-v0 Gymnasium environment, the fitness providers that evolve the controller's networks, make evolve.",
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'evolve = epuck_gym.evolve:main',
        ],
        'ann_core.fitness': [
            'epuck-avoid = epuck_gym.fitness:AVOID',
            'epuck-seek = epuck_gym.fitness:SEEK',
            'epuck-learned-fusion = epuck_gym.fitness:LEARNED_FUSION',
        ],
    },
)
