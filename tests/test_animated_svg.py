"""The animated SVG: the painting's own SVG with timing, drawn by Chromium as it paints itself.

Chromium is Debian's ``chromium`` driven by Playwright (.ci/run installs it); elsewhere a
missing browser skips the browser's tests, under CI it fails them.
"""

from __future__ import annotations

import io
import os
import re
import shutil

import numpy as np
import pytest
from PIL import Image

import painterly_vec as pv
from painterly_vec.cli import main
from painterly_vec.errors import OptionError
from painterly_vec.formats.svg_animation import MAX_STEPS, animated_svg, stroke_delays

from .conftest import small_photo

CHROMIUM = "/usr/bin/chromium"
RENDERER_TOLERANCE = 2.0  # mean |difference| between renderers, as tests/test_renderers.py


@pytest.fixture(scope="module")
def painting() -> pv.Painting:
    return pv.paint(small_photo("astronaut", 96)[16:80], "impressionist", seed=0)


@pytest.fixture(scope="module")
def browser():
    if not shutil.which(CHROMIUM) or not _has_playwright():
        if os.environ.get("CI"):
            pytest.fail("chromium or playwright is missing; .ci/run should have installed it")
        pytest.skip("chromium or playwright is not installed")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        launched = playwright.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox"])
        yield launched
        launched.close()


def _has_playwright() -> bool:
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return False
    return True


def test_it_is_the_painting_svg_with_its_strokes_in_timed_groups(painting):
    text = animated_svg(painting, seconds=3)
    plain = painting.to_svg()
    # The writer's own text: the same head and canvas, the same strokes in the same order...
    assert text[: text.index("<style>")] == plain[: plain.index("<g id=\"canvas\"")]
    strokes = [line for line in text.splitlines() if line.startswith(("<path", "<circle"))]
    assert strokes == [line for line in plain.splitlines()
                       if line.startswith(("<path", "<circle"))]
    # ... the same layers, and nothing else but the style sheet and the steps' groups.
    untimed = re.sub(r'<style>[^<]*</style>\n|<g class="painterly-step" style="[^"]*">\n',
                     "", text)
    assert untimed.count("</g>") - plain.count("</g>") == text.count('class="painterly-step"')
    assert re.sub(r"</g>\n(?=</g>|<g class|<path|<circle)", "", untimed) == \
        re.sub(r"</g>\n(?=</g>|<g class|<path|<circle)", "", plain)


def test_delays_grow_in_painted_order_over_the_seconds(painting):
    delays = np.concatenate(stroke_delays(painting, seconds=3))
    assert len(delays) == painting.stroke_count
    assert delays[0] == 0 and np.all(np.diff(delays) >= 0)
    assert len(np.unique(delays)) == MAX_STEPS  # more strokes than steps
    assert 2900 <= delays[-1] < 3000


def test_every_stroke_gets_its_delay_in_the_browser(painting, browser, tmp_path):
    path = tmp_path / "a.svg"
    path.write_text(animated_svg(painting, seconds=3))
    page = browser.new_page()
    page.goto(path.as_uri())
    shown = page.evaluate("""() => [...document.querySelectorAll('path, circle')].map(e => {
        const step = getComputedStyle(e.parentElement);
        return [e.parentElement.getAttribute('class'), step.animationName,
                parseFloat(step.animationDelay) * 1000];
    })""")
    animations = page.evaluate("document.getAnimations().length")
    page.close()
    assert len(shown) == painting.stroke_count
    assert {(kind, name) for kind, name, _ in shown} == {("painterly-step", "painterly-stroke")}
    assert np.allclose([delay for *_, delay in shown],
                       np.concatenate(stroke_delays(painting, seconds=3)))
    assert animations <= MAX_STEPS + len(painting.layers)  # one a step, not one a stroke


def screenshot(page, width: int, height: int) -> np.ndarray:
    png = page.screenshot(clip={"x": 0, "y": 0, "width": width, "height": height})
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(np.float32)


def test_it_ends_as_the_painting_and_starts_bare(painting, browser, tmp_path):
    path = tmp_path / "a.svg"
    path.write_text(animated_svg(painting, seconds=3))
    page = browser.new_page(viewport={"width": painting.width, "height": painting.height})
    # The animations' clock stopped before the page loads: none has begun when it is read.
    devtools = page.context.new_cdp_session(page)
    devtools.send("Animation.enable")
    devtools.send("Animation.setPlaybackRate", {"playbackRate": 0})
    page.goto(path.as_uri())
    steps = page.evaluate("document.getAnimations().length")
    assert steps == animated_svg(painting, seconds=3).count('class="painterly-step"')
    ours = painting.render().astype(np.float32)
    states = {}
    for name, time in (("start", 0), ("middle", 1500), ("end", None)):
        # Every animation held at that time (or finished), then two frames drawn before the
        # picture is taken.
        action = "a.finish()" if time is None else f"a.pause(); a.currentTime = {time};"
        page.evaluate(f"""() => new Promise(done => {{
            document.getAnimations().forEach(a => {{ {action} }});
            requestAnimationFrame(() => requestAnimationFrame(done));
        }})""")
        states[name] = screenshot(page, painting.width, painting.height)
    page.close()
    assert np.abs(states["end"] - ours).mean() < RENDERER_TOLERANCE
    canvas = np.array(painting.canvas, dtype=np.float32)
    assert np.abs(states["start"] - canvas).max() == 0  # nothing painted yet
    # Half way it is neither: the comparison above can fail.
    assert np.abs(states["middle"] - ours).mean() > RENDERER_TOLERANCE
    assert np.abs(states["middle"] - canvas).mean() > RENDERER_TOLERANCE


def test_the_timing_stays_small_whatever_the_strokes(painting):
    added = len(animated_svg(painting)) - len(painting.to_svg())
    assert 0 < added < 100 * (MAX_STEPS + len(painting.layers))


@pytest.mark.parametrize("seconds", [0, -1, float("inf"), 4000])
def test_bad_seconds_are_refused(painting, seconds):
    with pytest.raises(OptionError, match="timelapse_seconds"):
        animated_svg(painting, seconds=seconds)


def test_cli_writes_the_animated_svg(tmp_path, capsys, painting):
    photo = tmp_path / "in.png"
    Image.fromarray(small_photo("astronaut", 96)[16:80]).save(photo)
    target = tmp_path / "anim.svg"
    code = main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--animated-svg",
                 str(target), "--timelapse-seconds", "3"])
    assert code == 0, capsys.readouterr().err
    assert target.read_text() == animated_svg(painting, seconds=3)
    assert main(["paint", str(photo), "-o", str(tmp_path / "a.svg"), "--animated-svg",
                 str(photo)]) == 2
    assert "--animated-svg" in capsys.readouterr().err


def test_the_animated_svg_prints_at_the_size_asked_as_the_painting_does(tmp_path, painting):
    photo = tmp_path / "in.png"
    Image.fromarray(small_photo("astronaut", 96)[16:80]).save(photo)
    target, still = tmp_path / "anim.svg", tmp_path / "a.svg"
    assert main(["paint", str(photo), "-o", str(still), "--animated-svg", str(target),
                 "--size", "80mm", "-q"]) == 0
    root = re.search(r"<svg [^>]*>", target.read_text()).group(0)
    assert 'width="80mm"' in root and 'height="53.333mm"' in root  # 96 x 64 px
    assert root == re.search(r"<svg [^>]*>", still.read_text()).group(0)
    assert target.read_text() == animated_svg(painting, seconds=6, width="80mm",
                                                height="53.333mm")


def test_a_painting_without_strokes_has_no_step(tmp_path):
    bare = pv.Painting(40, 30, (10, 200, 60), (pv.Layer.empty(8.0, 1.0),))
    text = animated_svg(bare, seconds=1)
    assert "painterly-step\"" not in text and text.count("<style>") == 1


def test_render_draws_its_end_state_the_painting(tmp_path, painting, capsys):
    import cv2

    animated, plain = tmp_path / "anim.svg", tmp_path / "plain.svg"
    animated.write_text(animated_svg(painting, seconds=3))
    painting.to_svg(plain)
    for source in (animated, plain):
        assert main(["render", str(source), "-o", str(source.with_suffix(".png"))]) == 0
    drawn = cv2.imread(str(animated.with_suffix(".png")))[..., ::-1]
    assert np.array_equal(drawn, cv2.imread(str(plain.with_suffix(".png")))[..., ::-1])
    assert np.abs(drawn.astype(int) - painting.render()).mean() < RENDERER_TOLERANCE


@pytest.mark.parametrize(("change", "words"), [
    (("linear both}", "linear both}\n@import url(x.css);"), "<style> is not the self-drawing"),
    (('class="painterly-step"', 'class="painterly-step" onload="x()"'), "a layer holds <g>"),
    (('animation-delay:0ms', 'animation-delay:0ms;fill:url(#a)'), "a layer holds <g>"),
])
def test_render_refuses_a_style_or_step_it_never_writes(tmp_path, painting, capsys, change,
                                                       words):
    source = tmp_path / "anim.svg"
    source.write_text(animated_svg(painting, seconds=3).replace(*change, 1))
    assert main(["render", str(source), "-o", str(tmp_path / "a.png")]) == 1
    assert words in capsys.readouterr().err
