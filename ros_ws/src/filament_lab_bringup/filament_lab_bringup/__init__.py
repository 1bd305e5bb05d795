"""filament_lab_bringup: launch files, parameters and layouts; :mod:`.arguments` is what the
launch files share."""

__all__ = ["arguments"]
