"""Control of the I-AUV: vehicle PID with thruster allocation, arm CLIK, geometric decoupling,
finger force/position control, trajectory generation."""
