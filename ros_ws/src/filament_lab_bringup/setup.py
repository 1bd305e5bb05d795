"""ament_python package filament_lab_bringup: launch files, parameters and layouts only."""

from glob import glob

from setuptools import setup

PACKAGE = "filament_lab_bringup"

setup(
    name=PACKAGE,
    version="0.1.0",
    packages=[PACKAGE],
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + PACKAGE]),
        ("share/" + PACKAGE, ["package.xml"]),
        ("share/" + PACKAGE + "/launch", glob("launch/*.launch.py")),
        ("share/" + PACKAGE + "/config", glob("config/*.yaml")),
        ("share/" + PACKAGE + "/foxglove", glob("foxglove/*.json")),
    ],
    extras_require={"test": ["pytest"]},
    zip_safe=True,
    maintainer="filament-lab maintainers",
    maintainer_email="maintainers@filament-lab.org",
    description="Launch files, parameter YAML per system and the Foxglove layout of filament-lab.",
    license="Apache-2.0",
    python_requires=">=3.10",
)
