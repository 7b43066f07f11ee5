"""Many photographs painted as one task each, on any engine; outputs written by the caller.
"""
