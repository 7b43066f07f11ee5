"""Makes examples/studio.png: the studio in Debian's Chromium, as its tests drive it, with
astronaut painted and a 4-pen plot's estimate. Run from the repository:
``python examples/studio_screenshot.py``."""

from __future__ import annotations

import io
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from tests.studio_harness import chromium, studio_server, wait_until  # noqa: E402


def main() -> None:
    with studio_server() as (url, _), chromium() as browser:
        page = browser.new_page(viewport={"width": 1400, "height": 860})
        page.goto(url)
        page.wait_for_selector("#fields .field", state="attached")
        page.select_option("#example", "astronaut")
        page.click("#open-example")
        page.wait_for_selector("#painting[data-state=done]", state="attached", timeout=60_000)
        page.fill("#size", "200mm")
        page.fill("#pens", "4")
        page.check("#plot-order")
        page.dispatch_event("#pens", "change")
        wait_until(lambda: page.evaluate(
            "document.querySelector('#estimate').textContent.includes('in plot order') && "
            "document.querySelectorAll('#pen-previews figure').length === 4"), timeout=60)
        shot = page.screenshot()
    from PIL import Image  # 256 colours: a third of the bytes, and the page looks the same

    image = Image.open(io.BytesIO(shot)).convert("RGB").quantize(256, dither=Image.Dither.NONE)
    image.save(ROOT / "examples" / "studio.png", optimize=True)


if __name__ == "__main__":
    main()
