"""The live view: the ROS graph over the Foxglove WebSocket protocol (`scripts/iauv live`, `mission --live`)."""
