#!/usr/bin/env bash
# Re-makes every file in examples/ from the photograph it holds (scikit-image's astronaut,
# scaled to 256 x 256 and saved as examples/astronaut.png).
set -euo pipefail
cd "$(dirname "$0")"
for style in impressionist expressionist colorist-wash pointillist; do
    painterly-vec paint astronaut.png --style "$style" --seed 0 \
        -o "astronaut-$style.svg" --png "astronaut-$style.png"
done
# The paper's Figure 2: the painting after each layer (brushes 8, 4 and 2).
painterly-vec paint astronaut.png --style impressionist -o astronaut-impressionist.svg \
    --layers-dir layers
# The Impressionist painting being made (README): 5 s of strokes, then 2 s of the painting.
painterly-vec paint astronaut.png --style impressionist -o astronaut-impressionist.svg \
    --timelapse astronaut-timelapse.gif --timelapse-seconds 5 --timelapse-hold 2
# The Expressionist SVG (14,000 long strokes) is kept compressed; Inkscape opens .svgz as is.
gzip -n -9 -c astronaut-expressionist.svg > astronaut-expressionist.svgz
rm astronaut-expressionist.svg
# astronaut-emphasis.png (the photo, without, with --emphasis auto, the map) is made by
# bench/bench_emphasis.py --figure examples/astronaut-emphasis.png, with its figures.
# The studio as its tests see it (needs pip install ".[studio]", playwright and chromium).
python studio_screenshot.py
