from setuptools import find_packages, setup

package_name = 'ann_core'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={'ann_core': ['defaults.yml', 'scripts/*.yml', 'cases/*.yml', 'networks/*.yml', 'networks/evolved/*.yml', 'networks/evolved/*.json', 'networks/learned/*.yml', 'networks/learned/*.json', 'networks/learned/*.png']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/ann_core']),
        ('share/ann_core', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description="The generic ANN framework of 'A Neural Network Controller for Webots': networks from YAML script files, training and testing from case files; backpropagation, Hebbian and Oja learning, recurrent settling, evolution (CMA-ES, REINFORCE), safe serialization. No ROS, no robot.",
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'ann_core = ann_core.cli:main',
        ],
    },
)
