"""The I-AUV's mission: phase machine (phases), sequencer node (sequencer_node), report (report)."""
