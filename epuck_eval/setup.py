from setuptools import find_packages, setup

package_name = 'epuck_eval'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/epuck_eval']),
        ('share/epuck_eval', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description='Measuring e-puck controllers without ROS: the fast path, world families, shortest paths and SPL, evaluation over many worlds, two runs compared episode by episode, run figures.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'evaluate = epuck_eval.evaluate:main',
            'compare = epuck_eval.compare:main',
        ],
    },
)
