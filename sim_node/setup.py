"""ament_python package sim_node; also installed by pip into .venv/ (see the Makefile)."""

from setuptools import find_packages, setup

PACKAGE = 'filament_lab_sim'

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=find_packages(include=[PACKAGE, PACKAGE + ".*"]),
    package_data={PACKAGE: ["py.typed"]},  # PEP 561: the package is typed
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
    ],
    install_requires=['filament_lab_bags', 'numpy', 'numba', 'tqdm'],
    extras_require={'test': ['pytest']},
    zip_safe=True,
    maintainer="filament-lab maintainers",
    maintainer_email="maintainers@filament-lab.org",
    description=("Simulated sources for filament-lab: the Brownian-dynamics engine and the "
                 "paper's sweeping model."),
    license="Apache-2.0",
    python_requires=">=3.10",
    entry_points={
        'console_scripts': [
            'sim_node = filament_lab_bags.nodestart:sim_node',
        ],
        'filament_lab.commands': [
            'sim = filament_lab_sim.cli:register_sim',
            'toy = filament_lab_sim.cli:register_toy',
        ],
    },
)
