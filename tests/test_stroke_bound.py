

def test_the_text_of_many_strokes_is_made_without_copies_of_it_or_a_list_a_point():
    """A point as Python lists and floats took about 200 bytes while stroke data was written
    (5.8 times its text), and the SVG's text was copied three times over."""
    import tracemalloc

    from painterly_vec.formats.strokes_json import painting_to_json

    image = np.random.default_rng(2).integers(0, 256, (160, 160, 3), dtype=np.uint8)
    style = load_style("impressionist").with_overrides({"radii": [0.25], "threshold": 0})
    painting = pv.paint(image, style)
    assert painting.stroke_count > 20_000
    for write in (painting_to_json, painting.to_svg):
        tracemalloc.start()
        try:
            text = write(painting)
            peak = tracemalloc.get_traced_memory()[1]
        finally:
            tracemalloc.stop()
        assert peak < 2.5 * len(text), (write, peak / len(text))
