from setuptools import find_packages, setup

package_name = 'epuck_viz'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    package_data={package_name: ['viewer_site/*']},
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/epuck_viz']),
        ('share/epuck_viz', ['package.xml']),
    ],
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='epuck-ann maintainers',
    maintainer_email='maintainers@epuck-ann.example.org',
    description='The Foxglove live view of the e-puck system: scene, layout and a protocol client.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'live_view = epuck_viz.live_view:main',
            'viewer = epuck_viz.viewer:main',
        ],
    },
)
