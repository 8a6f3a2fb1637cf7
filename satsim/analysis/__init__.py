"""Analysis stage: FRF records and error measures, resultants, mode groups and shapes, UFF
nodes and traces, correlation with measurements; for run-ups, order tracking, windows and
flags, Campbell diagrams and whirl."""
