"""What every package of the I-AUV stack shares (docs/architecture.md, "Packages").

Pure modules here (no rclpy); the ROS plumbing is the `ros` subpackage.
"""
