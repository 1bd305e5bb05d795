"""ament_python package tracker_node; also installed by pip into .venv/ (see the Makefile)."""

from setuptools import find_packages, setup

PACKAGE = 'filament_lab_tracker'

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, PACKAGE + ".*"]),
    package_data={PACKAGE: ["py.typed"]},  # PEP 561: the package is typed
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['filament_lab_bags', 'numba', 'numpy', 'opencv-python-headless',
                      'scikit-image', 'scipy',
                      'pyyaml', 'tqdm'],
    extras_require={'test': ['pytest']},
    zip_safe=True,
    maintainer="filament-lab maintainers",
    maintainer_email="maintainers@filament-lab.org",
    description='Camera tracking of filaments and tracers into the filament-lab topics.',
    license="Apache-2.0",
    python_requires=">=3.10",
    entry_points={
        'console_scripts': [
            'tracker_node = filament_lab_bags.nodestart:tracker_node',
        ],
        'filament_lab.commands': [
            'track = filament_lab_tracker.cli:register_track',
            'calibrate = filament_lab_tracker.cli:register_calibrate',
        ],
    },
)
