"""The paper's algorithm: references, the grid of start points, strokes along isocontours, a layer
per brush; budgets, working sizes and emphasis.
"""
