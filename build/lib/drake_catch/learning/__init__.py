"""The paper's learned pipeline: datasets, torch networks, training and weights files."""
