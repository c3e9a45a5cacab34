"""The I-AUV multibody model, sensor models and simulator node."""
