"""ament_python package bags; also installed by pip into .venv/ (see the Makefile)."""

from setuptools import find_packages, setup

PACKAGE = 'filament_lab_bags'

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, PACKAGE + ".*"]),
    package_data={PACKAGE: ["py.typed"]},  # PEP 561: the package is typed
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['numpy', 'rosbags>=0.10', 'mcap>=1.1', 'pyyaml', 'ruamel.yaml>=0.17'],
    extras_require={'test': ['pytest']},
    zip_safe=True,
    maintainer="filament-lab maintainers",
    maintainer_email="maintainers@filament-lab.org",
    description=('The filament-lab topic contract, MCAP bag writing and streaming reading, '
                 'the bag recorder and replay nodes.'),
    license="Apache-2.0",
    python_requires=">=3.10",
    entry_points={
        'console_scripts': [
            'recorder = filament_lab_bags.nodestart:recorder',
            'replay = filament_lab_bags.nodestart:replay',
        ],
    },
)
