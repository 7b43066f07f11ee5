"""Video: every frame painted in one style, coherent in time.

:mod:`.painter` carries strokes from frame to frame, moved by the optical flow of
:mod:`.flow`; :mod:`.coherence` decides which stay; :mod:`.frames` reads input
frames and their times; :mod:`.encode` writes the video through FFmpeg's libraries
(:mod:`painterly_vec.formats.video_output`, the codecs by container in
:mod:`painterly_vec.formats.codecs`), with the input's sound
(:mod:`painterly_vec.formats.sound`) over the frames' times (:mod:`.timeline`); :mod:`.job`
runs a whole resumable job with its SVG, PNG and state files.
"""
