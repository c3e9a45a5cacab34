"""Perception of the I-AUV: POSIT pose estimation from camera images, navigation filter, grasp planning."""
