"""Video: every frame painted in one style, coherent in time.

:mod:`.painter` carries strokes from frame to frame, moved by the optical flow of
:mod:`.flow`; :mod:`.coherence` decides which stay; :mod:`.frames` reads input
frames and writes the video; :mod:`.job` runs a whole resumable job with its SVG, PNG and
state files.
"""
