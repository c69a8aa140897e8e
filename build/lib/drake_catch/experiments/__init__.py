"""Experiments over many seeded throws: the batch engine, the paper's section V, reports."""
