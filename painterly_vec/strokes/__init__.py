"""What a painting is and how it is drawn: strokes as packed B-spline geometry (discs or curves),
their SVG markup and cairo rasters.
"""
