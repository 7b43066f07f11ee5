"""What every room stands on: whole-file writes, bounded reading of input files, colours, seeds and
the resource limits.
"""
