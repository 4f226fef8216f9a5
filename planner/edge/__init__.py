"""The file edge: scenario YAML, the CSV and other writers, the parallel executor."""
