"""Launching: the stack's processes in place of launch files (launcher), the mission's configuration
(mission_config), `scripts/iauv mission` (mission) and its console output (console)."""
