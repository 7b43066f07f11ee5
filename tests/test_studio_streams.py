"""The studio's page through long work, in Debian's Chromium: a painting whose last layer is
larger than the stream's backlog bound, a stream that stops or breaks off, and requests that
take many seconds, each told on the page while it lasts."""

from __future__ import annotations

import json
import signal
import urllib.request

import pytest

from .studio_harness import (
    chromium,
    need_the_browser,
    start_a_long_painting,
    studio_server,
    wait_until,
)

need_the_browser()



@pytest.fixture(scope="module")
def browser():
    with chromium() as browser:
        yield browser


def open_page(browser, url: str):
    page = browser.new_context(accept_downloads=True,
                               viewport={"width": 1400, "height": 900}).new_page()
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.goto(url)
    page.wait_for_selector("#fields .field", state="attached")
    page.errors = errors
    return page


def open_example(page, name: str) -> None:
    page.select_option("#example", name)
    page.click("#open-example")


def recent(url: str) -> list[dict]:
    with urllib.request.urlopen(url + "api/status", timeout=20) as response:
        return json.loads(response.read())["recent"]


@pytest.mark.slow
def test_an_expressionist_astronaut_is_painted_to_done(browser):
    # Its third layer is one line of about 16 MB, more than the stream's backlog bound: the
    # end event that follows it must still come.
    with studio_server() as (url, _):
        page = open_page(browser, url)
        page.select_option("#style", "expressionist")
        page.dispatch_event("#style", "change")
        open_example(page, "astronaut")
        page.wait_for_selector("#painting[data-state=done]", state="attached", timeout=120_000)
        assert page.evaluate("studio.arrived") == [1, 2, 3]
        assert page.inner_text("#status").startswith("done: 53,393 strokes in ")
        assert page.is_enabled("#play") and page.is_enabled("button[data-download=svg]")
        assert page.locator("#painting svg > g").count() == 4  # the canvas and 3 layers
        assert recent(url)[-1]["outcome"] == "done"
        assert page.is_hidden("#message") and not page.errors, page.errors


@pytest.mark.slow
def test_a_stream_that_stops_sending_is_told_until_it_sends_again(browser):
    with studio_server() as (url, process):
        page = open_page(browser, url)
        start_a_long_painting(page, timeout=60)
        process.send_signal(signal.SIGSTOP)  # the server sends nothing, the stream held open
        try:
            page.wait_for_selector("#message.error", state="visible", timeout=60_000)
            assert "the studio has sent nothing for" in page.inner_text("#message")
            assert page.get_attribute("#painting", "data-stalled") == ""
        finally:
            process.send_signal(signal.SIGCONT)
        page.wait_for_selector("#message", state="hidden", timeout=60_000)  # it speaks again
        page.wait_for_selector("#painting[data-state=done]", state="attached", timeout=120_000)
        assert page.get_attribute("#painting", "data-stalled") is None
        assert not page.errors, page.errors


@pytest.mark.slow
def test_a_stream_broken_off_is_told_and_not_left_painting(browser):
    with studio_server() as (url, process):
        page = open_page(browser, url)
        start_a_long_painting(page, timeout=60)
        process.kill()  # the server gone in the middle of a painting
        page.wait_for_selector("#painting[data-state=error]", state="attached", timeout=60_000)
        assert "the studio's stream broke off" in page.inner_text("#message")
        assert page.inner_text("#status") == "not painted"
        assert page.is_disabled("#play")


RECORD = """() => { window.seen = []; const box = document.getElementById('working');
  new MutationObserver(() => window.seen.push({ shown: !box.hidden, working: box.textContent,
    estimate: document.getElementById('estimate').textContent }))
    .observe(box, { childList: true, characterData: true, subtree: true, attributes: true }); }"""


@pytest.mark.slow
def test_a_plot_estimate_and_a_download_say_what_they_are_doing(browser):
    with studio_server() as (url, _):
        page = open_page(browser, url)
        open_example(page, "astronaut")
        page.wait_for_selector("#painting[data-state=done]", state="attached", timeout=60_000)
        wait_until(lambda: page.is_hidden("#working"))
        page.evaluate(RECORD)
        page.fill("#size", "200mm")
        page.fill("#pens", "stabilo-point-88:4")
        page.check("#plot-order")
        page.dispatch_event("#pens", "change")
        page.wait_for_selector("#working", state="visible")
        assert page.inner_text("#working").startswith("estimating the plot… ")
        page.wait_for_selector("#pen-previews figure:nth-child(4)", state="attached",
                               timeout=120_000)
        wait_until(lambda: page.is_hidden("#working"))
        seen = page.evaluate("window.seen")
        during = [s for s in seen if s["shown"] and "estimating the plot" in s["working"]]
        assert during and all("pen down" not in s["estimate"] for s in during), seen
        page.evaluate(RECORD)
        with page.expect_download(timeout=120_000) as info:
            page.click("button[data-download=plot]")
        assert info.value.suggested_filename == "astronaut-impressionist-plot.svg"
        wait_until(lambda: page.is_hidden("#working"))
        assert any(s["shown"] and s["working"].startswith("making the plot SVG… ")
                   for s in page.evaluate("window.seen"))
        assert page.is_hidden("#message") and not page.errors, page.errors
