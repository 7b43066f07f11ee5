"""Files a painting is read from or written to: photographs, printed sizes, PDF, stroke data, our
own SVG read back, and the SVG that paints itself.
"""
