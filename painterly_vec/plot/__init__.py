"""Pen plotter output: pen sets, colour quantization, stroke order, and pen passes that fill.

A plotter draws a layer per pen, each path as one pen-down line, so a painting for it is
re-cut into one group per pen (:mod:`.pens`, :mod:`.groups`), each group ordered to keep the
pen-up travel short (:mod:`.route`: nearest neighbour, then :mod:`.two_opt`, both on the
nearest path ends :mod:`.near` finds), and optionally each brush stroke replaced by parallel
passes of the pen that cover what the brush covered (:mod:`.passes`). :mod:`.svg` writes the
groups as plotter layers, :mod:`.render` draws them with cairo; :mod:`.paths` holds the packed
pen paths they all pass around.
"""
