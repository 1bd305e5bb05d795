"""colcon test: every module of filament_lab imports, and package.xml declares its imports."""

from pathlib import Path

from filament_lab_bags import packaging

PACKAGE = Path(__file__).resolve().parents[1]


def test_package_xml_declares_every_import():
    assert packaging.undeclared(PACKAGE) == []


def test_every_module_imports():
    assert packaging.unimportable(PACKAGE) == []
