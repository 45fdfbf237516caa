from setuptools import find_packages, setup

package_name = 'wander_node'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/wander_node']),
        ('share/wander_node', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description="The report's further work: a wander layer that looks around and follows walls, a wheel-speed suggestion on wander/wheels.",
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'wander_node = wander_node.__main__:main',
        ],
    },
)
