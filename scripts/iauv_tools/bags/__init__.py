"""Bags: the rosbag2 MCAP recorder, replay, `bag info`, and the reader they share."""
