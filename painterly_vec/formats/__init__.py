"""Files a painting is read from or written to: photographs read within budgets, PDF, stroke
data, a painting's exact arrays, our own SVG read back, the SVG that paints itself, and video
files (through FFmpeg's libraries, with an input's sound) and GIFs written a frame at a time.
"""
