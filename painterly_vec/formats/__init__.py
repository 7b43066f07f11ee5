"""Files a painting is read from or written to: photographs read within budgets, PDF, stroke
data, a painting's exact arrays, our own SVG read back, and the SVG that paints itself.
"""
