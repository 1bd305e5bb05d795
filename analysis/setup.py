"""ament_python package analysis; also installed by pip into .venv/ (see the Makefile)."""

from setuptools import find_packages, setup

PACKAGE = 'filament_lab_analysis'

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, PACKAGE + ".*"]),
    package_data={PACKAGE: ["data/*.json", "py.typed"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['filament_lab_bags', 'numpy', 'numba', 'scipy', 'matplotlib', 'tqdm',
                      'opencv-python-headless', 'foxglove-sdk'],
    extras_require={'test': ['pytest']},
    zip_safe=True,
    maintainer="filament-lab maintainers",
    maintainer_email="maintainers@filament-lab.org",
    description=('Cluster statistics, P(s), growth fits, persistence length, sweep width W '
                 'and offline reprocessing of filament-lab bags.'),
    license="Apache-2.0",
    python_requires=">=3.10",
    entry_points={
        'console_scripts': [
            'analysis_node = filament_lab_bags.nodestart:analysis_node',
        ],
        'filament_lab.commands': [
            'reprocess = filament_lab_analysis.cli:register_reprocess',
        ],
    },
)
