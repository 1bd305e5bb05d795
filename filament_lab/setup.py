"""ament_python package filament_lab; also installed by pip into .venv/ (see the Makefile)."""

from setuptools import find_packages, setup

PACKAGE = 'filament_lab'

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, PACKAGE + ".*"]),
    package_data={PACKAGE: ["data/*.csv", "py.typed"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['filament_lab_bags', 'filament_lab_analysis', 'filament_lab_sim', 'numpy',
                      'tqdm', 'pyyaml',
                      'matplotlib', 'dask[distributed]'],
    extras_require={'test': ['pytest']},
    zip_safe=True,
    maintainer="filament-lab maintainers",
    maintainer_email="maintainers@filament-lab.org",
    description=("The workflows across the simulator and the analysis (sweep, compare, "
                 "figures) and the filament-lab command line."),
    license="Apache-2.0",
    python_requires=">=3.10",
    entry_points={
        'console_scripts': [
            'filament-lab = filament_lab.cli:main',
        ],
        'filament_lab.commands': [
            'sweep = filament_lab.commands:register_sweep',
            'compare = filament_lab.commands:register_compare',
            'figures = filament_lab.commands:register_figures',
        ],
    },
)
