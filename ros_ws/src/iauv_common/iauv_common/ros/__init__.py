"""The ROS plumbing every node of the stack shares: QoS, parameters, message conversions, the lean
executor, node spinning and the container, and the base classes of the stack's nodes."""
