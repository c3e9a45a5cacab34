"""The conformance kit: checks a running simulator against contract v2 (`scripts/iauv conformance`)."""
