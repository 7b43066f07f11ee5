"""The studio in a real browser: Debian's Chromium driven by Playwright, the server started as
``painterly-vec studio`` on a free port of 127.0.0.1 (under memory and CPU limits)."""

from __future__ import annotations

import json
import re
import socket
import sys
import urllib.error
import urllib.request
import xml.etree.ElementTree as ET
from pathlib import Path

import cv2
import pytest

from painterly_vec.cli import main
from painterly_vec.style import Style, style_fields

from .conftest import small_photo
from .studio_harness import (
    BRUSHES,
    chromium,
    need_the_browser,
    set_field,
    start_a_long_painting,
    studio_server,
    wait_until,
)
from .test_hostile import png_claiming

need_the_browser()

SVG = "{http://www.w3.org/2000/svg}"


@pytest.fixture(scope="module")
def photo(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("studio") / "cat.png"
    cv2.imwrite(str(path), small_photo("chelsea", 96)[..., ::-1])  # 96 x 64
    return path


@pytest.fixture(scope="module")
def server():
    with studio_server() as (url, process):
        yield url


@pytest.fixture(scope="module")
def browser():
    with chromium() as browser:
        yield browser


@pytest.fixture
def page(browser, server):
    context = browser.new_context(accept_downloads=True, viewport={"width": 1400, "height": 900})
    page = context.new_page()
    errors: list[str] = []
    page.on("pageerror", lambda error: errors.append(str(error)))
    page.goto(server)
    page.wait_for_selector("#fields .field", state="attached")
    yield page
    context.close()
    assert not errors, errors


def get(url: str, headers: dict | None = None, data: bytes | None = None):
    """(status, body) of a request to the studio."""
    request = urllib.request.Request(url, data=data, headers=headers or {})
    try:
        with urllib.request.urlopen(request, timeout=20) as response:
            return response.status, response.read()
    except urllib.error.HTTPError as error:
        return error.code, error.read()


def status(server: str) -> dict:
    return json.loads(get(server + "api/status")[1])


def painted(page, timeout: float = 30_000) -> None:
    page.wait_for_selector("#painting[data-state=done]", state="attached", timeout=timeout)


def test_the_page_loads_offline_with_a_control_per_style_field(browser, server):
    context = browser.new_context()
    asked: list[str] = []

    def route(request_route):
        asked.append(request_route.request.url)
        if request_route.request.url.startswith(server):
            request_route.continue_()
        else:
            request_route.abort()

    context.route("**/*", route)
    page = context.new_page()
    page.goto(server)
    page.wait_for_selector("#fields .field", state="attached")
    assert page.inner_text("#status") == "ready"
    assert asked and all(url.startswith(server) for url in asked), asked
    shown = page.eval_on_selector_all("[data-field]", "nodes => nodes.map(n => n.dataset.field)")
    assert shown == [f["name"] for f in style_fields() if f["kind"] != "text"]
    assert page.input_value("#field-threshold") == "100"  # impressionist's
    context.close()


def test_the_description_is_the_style_dataclass():
    described = {f["name"]: f for f in style_fields()}
    assert list(described) == list(Style.__dataclass_fields__)
    opacity = described["opacity"]
    assert (opacity["low"], opacity["high"], opacity["low_inclusive"]) == (0.0, 1.0, False)
    assert described["stroke"]["choices"] == ["spline", "circle", "line"]
    for entry in described.values():  # each range holds the default, and the low end is kept
        if entry["kind"] in ("number", "integer"):
            assert entry["low"] <= entry["default"] <= entry["high"]
            edge = {entry["name"]: entry["low"]}
            if entry["name"] == "max_length":
                edge["min_length"] = 0
            if entry["low_inclusive"]:
                Style().with_overrides(edge)
            else:
                with pytest.raises(ValueError, match=entry["name"]):
                    Style().with_overrides(edge)


def test_an_upload_paints_and_its_layers_arrive_in_order(page, photo, tmp_path):
    page.set_input_files("#photo-file", str(photo))
    painted(page)
    assert page.evaluate("studio.arrived") == [1, 2, 3]
    groups = page.eval_on_selector_all(
        "#painting svg > g", "gs => gs.map(g => [g.id, g.childElementCount])")
    assert main(["paint", str(photo), "-o", str(tmp_path / "cli.svg"), "-q"]) == 0
    root = ET.parse(tmp_path / "cli.svg").getroot()
    assert groups == [[g.get("id"), len(g)] for g in root.findall(f"{SVG}g")]
    rows = page.eval_on_selector_all("#layers tbody tr",
                                     "rows => rows.map(r => r.cells[2].textContent)")
    assert rows == [str(count) for _, count in groups[1:]]  # strokes per layer
    # Every stroke as the file has it: its id, colour and geometry, in order.
    keys = ("id", "stroke", "d", "cx", "cy", "r", "fill")
    shown = page.evaluate(f"Array.from(document.querySelectorAll('#painting svg > g:not("
                          f"#canvas) > *')).map(s => {list(keys)}.map(k => s.getAttribute(k)))")
    strokes = [[e.get(k) for k in keys] for g in root.findall(f"{SVG}g")[1:] for e in g]
    assert shown == strokes and len(strokes) > 100


def test_a_changed_control_repaints_and_cancels_the_painting_under_way(page, server):
    start_a_long_painting(page)
    first = page.evaluate("studio.job")
    set_field(page, "radii", "32, 16")
    painted(page, 60_000)
    outcomes = {o["job"]: o for o in status(server)["recent"]}
    assert outcomes[first]["outcome"] == "cancelled"
    assert 1 <= outcomes[first]["layers"] < BRUSHES
    second = page.evaluate("studio.job")
    assert second != first and outcomes[second]["outcome"] == "done"
    assert page.evaluate("studio.arrived") == [1, 2]
    assert page.get_attribute("#painting", "data-job") == second


def test_a_closed_tab_cancels_its_painting(browser, server):
    page = browser.new_page()
    page.goto(server)
    page.wait_for_selector("#fields .field", state="attached")
    start_a_long_painting(page)
    job = page.evaluate("studio.job")
    page.close()
    outcome = wait_until(lambda: next((o for o in status(server)["recent"]
                                        if o["job"] == job), None), timeout=30)
    assert outcome["outcome"] == "cancelled" and outcome["layers"] < BRUSHES
    assert status(server)["running"] == 0


def download(page, kind: str) -> tuple[str, bytes]:
    with page.expect_download() as info:
        page.click(f"button[data-download={kind}]")
    done = info.value
    return done.suggested_filename, Path(done.path()).read_bytes()


def test_every_download_is_what_the_command_writes(page, photo, tmp_path, capsys):
    page.set_input_files("#photo-file", str(photo))
    page.fill("#seed", "7")
    set_field(page, "threshold", "60")
    set_field(page, "jitter_v", "0.3")
    wait_until(lambda: page.evaluate("studio.painting && studio.settings.seed === '7' && "
                                     "studio.settings.style.threshold === 60 && "
                                     "studio.settings.style.jitter_v === 0.3"))
    for selector, value in (("#size", "100mm"), ("#pens", "3")):
        page.fill(selector, value)
    page.check("#plot-order")
    page.dispatch_event("#pens", "change")
    page.wait_for_selector("#pen-previews figure:nth-child(3)", state="attached")
    assert "pen down" in page.inner_text("#estimate")
    files = {kind: download(page, kind) for kind in ("svg", "pdf", "png", "json", "plot",
                                                      "toml")}
    assert files["svg"][0] == "cat-impressionist.svg"
    style = tmp_path / files["toml"][0]
    style.write_bytes(files["toml"][1])
    out = {kind: tmp_path / f"cli.{kind}" for kind in ("svg", "pdf", "png", "json")}
    common = ["paint", str(photo), "--style", str(style), "--seed", "7", "--size", "100mm", "-q"]
    assert main([*common, "-o", str(out["svg"]), "--png", str(out["png"]), "--pdf",
                 str(out["pdf"]), "--json", str(out["json"])]) == 0
    assert main([*common, "-o", str(tmp_path / "plot.svg"), "--pens", "3",
                 "--plot-order"]) == 0
    for kind, path in out.items():
        assert files[kind][1] == path.read_bytes(), kind
    assert files["plot"][1] == (tmp_path / "plot.svg").read_bytes()
    assert b"threshold = 60" in files["toml"][1]
    command = page.inner_text("#command")
    assert "--seed 7" in command and "--pens 3 --plot-order" in command
    page.select_option("#style", "pointillist")  # then the downloaded style, loaded back
    assert page.input_value("#field-radii") == "4, 2"
    page.set_input_files("#style-file", str(style))
    wait_until(lambda: page.input_value("#field-threshold") == "60")
    assert page.input_value("#field-jitter_v") == "0.3"
    assert page.input_value("#field-radii") == "8, 4, 2"
    assert page.input_value("#style") == f"file: {style.name}"


def test_automatic_emphasis_paints_as_the_command_paints_it(page, photo, tmp_path):
    page.set_input_files("#photo-file", str(photo))
    wait_until(lambda: page.evaluate("studio.painting !== null"))
    page.select_option("#emphasis", "auto")
    wait_until(lambda: page.evaluate("studio.painting && studio.settings.emphasis === 'auto'"))
    assert "--emphasis auto" in page.inner_text("#command")
    name, svg = download(page, "svg")
    out = tmp_path / "cli.svg"
    assert main(["paint", str(photo), "-o", str(out), "--emphasis", "auto", "-q"]) == 0
    plain = tmp_path / "plain.svg"
    assert main(["paint", str(photo), "-o", str(plain), "-q"]) == 0
    assert svg == out.read_bytes() != plain.read_bytes()


def test_refining_paints_as_the_command_refines_and_shows_the_refined_strokes(page, photo,
                                                                             tmp_path):
    page.set_input_files("#photo-file", str(photo))
    wait_until(lambda: page.evaluate("studio.painting !== null"))
    page.evaluate("window.said = []; new MutationObserver(() => said.push("
                  "document.querySelector('#status').textContent)).observe("
                  "document.querySelector('#status'), {childList: true, subtree: true, "
                  "characterData: true})")
    # Set from a script, as set_field does: a filled field that keeps the focus would change
    # again when the download button takes it, and paint once more.
    page.evaluate("() => { const input = document.getElementById('refine'); "
                  "input.value = '0.5'; input.dispatchEvent(new Event('change', "
                  "{bubbles: true})); }")
    wait_until(lambda: page.evaluate("studio.painting && studio.refining === 1000"))
    assert "--refine 0.5" in page.inner_text("#command")
    assert any(text.startswith("refining (1,000 moves)") for text in page.evaluate("said"))
    name, svg = download(page, "svg")
    out, plain = tmp_path / "cli.svg", tmp_path / "plain.svg"
    assert main(["paint", str(photo), "-o", str(out), "--refine", "0.5", "-q"]) == 0
    assert main(["paint", str(photo), "-o", str(plain), "-q"]) == 0
    assert svg == out.read_bytes() != plain.read_bytes()
    # The page shows the refined strokes, in place of the layers painted first.
    shown = page.evaluate("[...document.querySelectorAll('#painting path')]"
                          ".map((path) => path.getAttribute('d'))")
    written = [path.get("d") for path in ET.fromstring(svg).iter(f"{SVG}path")]
    assert shown == written
    counts = [len(group.findall(f"{SVG}path")) for group in ET.fromstring(svg).findall(f"{SVG}g")
              if group.get("id", "").startswith("layer")]
    assert page.evaluate("[...document.querySelectorAll('#layers tbody tr')].map("
                         "(row) => row.children[2].textContent)") == [f"{n:,}" for n in counts]


def test_a_built_in_pen_set_plots_as_the_command_plots_it(page, photo, tmp_path):
    page.set_input_files("#photo-file", str(photo))
    wait_until(lambda: page.evaluate("studio.painting !== null"))
    assert "stabilo-point-88" in page.evaluate(
        "[...document.querySelectorAll('#pen-sets option')].map((o) => o.value)")
    page.fill("#pens", "stabilo-point-88:3")
    page.dispatch_event("#pens", "change")
    page.wait_for_selector("#pen-previews figure:nth-child(3)", state="attached")
    assert "--pens stabilo-point-88:3" in page.inner_text("#command")
    _, plot = download(page, "plot")
    out = tmp_path / "cli.svg"
    assert main(["paint", str(photo), "-o", str(out), "--pens", "stabilo-point-88:3", "-q"]) == 0
    assert plot == out.read_bytes()
    # A name that is no built-in set is refused, a file of the server's disk above all.
    page.fill("#pens", "/etc/passwd")
    page.dispatch_event("#pens", "change")
    wait_until(lambda: "must be a number of pens" in page.inner_text("#estimate"))


def test_a_pen_file_plots_as_the_command_plots_it(page, photo, tmp_path):
    bad = tmp_path / "bad-pens.toml"
    bad.write_text('[[pen]]\nname = "black"\n')
    page.set_input_files("#pen-file", str(bad))
    wait_until(lambda: "pen 1" in page.inner_text("#message"))
    pens = tmp_path / "pens.toml"
    pens.write_text('[[pen]]\nname = "sepia"\ncolor = "#704214"\nwidth = "0.3mm"\n\n'
                    '[[pen]]\nname = "cream"\ncolor = "#e0c8a0"\n')
    page.set_input_files("#pen-file", str(pens))
    page.set_input_files("#photo-file", str(photo))
    painted(page)
    page.wait_for_selector("#pen-previews figure:nth-child(2)", state="attached")
    assert "sepia #704214" in page.inner_text("#pen-file-info")
    assert [page.get_attribute(f"#pen-previews figure:nth-child({n}) img", "alt")
            for n in (1, 2)] == ["sepia", "cream"]
    _, plot = download(page, "plot")
    assert main(["paint", str(photo), "-o", str(tmp_path / "plot.svg"), "--pens", str(pens),
                 "-q"]) == 0
    assert plot == (tmp_path / "plot.svg").read_bytes()
    assert f"--pens {pens.name}" in page.inner_text("#command")


def test_a_dropped_photo_paints_and_play_draws_its_strokes_in_painted_order(page, photo):
    dropped = page.evaluate_handle(
        "([bytes, name]) => { const files = new DataTransfer(); files.items.add(new File("
        "[new Uint8Array(bytes)], name, {type: 'image/png'})); return files; }",
        [list(photo.read_bytes()), photo.name])
    page.dispatch_event("#stage", "drop", {"dataTransfer": dropped})
    painted(page)
    assert page.inner_text("#photo-info").startswith("cat.png: 96 x 64")
    strokes = "Array.from(document.querySelectorAll('#painting svg > g:not(#canvas) > *'))"
    total = page.evaluate(f"{strokes}.length")
    page.fill("#play-speed", "2")  # 100 strokes a second
    page.click("#play")
    # Which strokes show, in painted order, read in one go while it plays.
    seen = wait_until(lambda: (lambda v: v if sum(v) > 10 else None)(page.evaluate(
        f"{strokes}.map(s => getComputedStyle(s).visibility === 'visible')")))
    count = sum(seen)
    assert count < total and seen == [True] * count + [False] * (total - count)
    page.fill("#play-speed", "5")  # 100,000 a second: the rest at once
    wait_until(lambda: page.inner_text("#play") == "Play", timeout=30)
    assert page.evaluate(f"{strokes}.every(s => getComputedStyle(s).visibility === "
                         "'visible')")
    assert page.evaluate("document.querySelectorAll('#painting .shown, .playing').length") == 0


def test_a_bad_upload_shows_a_message_and_the_next_one_works(page, photo, tmp_path):
    text = tmp_path / "notes.png"
    text.write_text("not a picture")
    page.set_input_files("#photo-file", str(text))
    page.wait_for_selector("#message.error", state="visible")
    assert "not an image" in page.inner_text("#message")
    style = tmp_path / "bad.toml"
    style.write_text("threshold = -1\n")
    page.set_input_files("#style-file", str(style))
    wait_until(lambda: "threshold" in page.inner_text("#message"))
    page.set_input_files("#photo-file", str(photo))
    painted(page)
    assert page.is_hidden("#message")
    set_field(page, "min_length", "20")  # each value in range, the two at odds: the library's
    wait_until(lambda: "min_length = 20 is larger than max_length" in page.inner_text("#message"))
    assert page.get_attribute("#painting", "data-state") == "error"


@pytest.mark.parametrize(("body", "words"), [
    (b"", "is empty"),
    (png_claiming(40_000, 40_000), "more than the limit"),  # a bomb: refused by its header
    (b"GIF89a" + bytes(40), "not an image"),
])
def test_bad_uploads_are_refused_and_the_server_keeps_serving(server, body, words):
    code, answer = get(server + "api/photo?name=bad.png", data=body)
    assert code == 400 and words in json.loads(answer)["error"]
    assert get(server + "api/setup")[0] == 200


def test_an_upload_is_refused_by_its_declared_length_before_it_is_read(server):
    host, port = server.removeprefix("http://").rstrip("/").split(":")
    with socket.create_connection((host, int(port)), timeout=20) as sock:
        sock.sendall(f"POST /api/photo?name=big.png HTTP/1.1\r\nHost: {host}:{port}\r\n"
                     f"Content-Length: {10**12}\r\n\r\n".encode())
        answer = b""
        while b"more than the limit" not in answer and (part := sock.recv(4096)):
            answer += part
    assert answer.startswith(b"HTTP/1.1 413") and b"more than the limit" in answer


def test_a_foreign_origin_or_host_is_refused(server):
    own = server.removeprefix("http://").rstrip("/")
    assert get(server + "api/setup", {"Origin": f"http://{own}"})[0] == 200
    for headers in ({"Origin": "http://evil.example"}, {"Origin": "null"},
                    {"Host": "evil.example:" + own.split(":")[1]},
                    {"Host": own, "Origin": f"https://{own}"}):
        code, body = get(server + "api/setup", headers)
        assert code == 403 and b"refused" in body, headers
    code, _ = get(server + "api/example/chelsea", {"Origin": "http://evil.example"}, b"")
    assert code == 403


def test_the_host_rule():
    from painterly_vec.studio.safety import host_rule

    rule = host_rule("127.0.0.1", 8765)
    assert rule.allows("127.0.0.1:8765") and rule.allows("localhost:8765")
    assert rule.allows("[::1]:8765")  # an address cannot be rebound
    assert not rule.allows("127.0.0.1:8766") and not rule.allows("127.0.0.1")
    assert not rule.allows("attacker.example:8765")
    assert host_rule("studio.lan", 80).allows("studio.lan:80")


def test_the_studio_listens_beyond_this_machine_only_when_asked_and_says_so(photo):
    with studio_server(str(photo), "--host", "0.0.0.0") as (url, process):
        code, body = get(url + "api/setup")
        said = "".join(process.said)
    first = json.loads(body)["photo"]  # the PHOTO of the command line, opened first
    assert code == 200 and (first["name"], first["width"], first["height"]) == ("cat.png", 96, 64)
    assert said.count("\n") == 1 and "anyone who can reach this port" in said
    assert process.returncode == 0 and process.rest == "painterly-vec: studio stopped\n"


def test_studio_errors_are_one_line(capsys, tmp_path, monkeypatch):
    taken = socket.socket()
    taken.bind(("127.0.0.1", 0))
    taken.listen()
    port = taken.getsockname()[1]
    cases = [(["--port", str(port)], 1, "is in use"),
             ([str(tmp_path / "none.png")], 1, "does not exist"),
             (["--port", "70000"], 2, "--port"),
             (["--host", "no-such-host.invalid"], 1, "cannot listen on 'no-such-host.invalid'")]
    try:
        for args, code, words in cases:
            assert main(["studio", "--no-browser", *args]) == code
            err = capsys.readouterr().err
            assert err.count("\n") == 1 and words in err, err
    finally:
        taken.close()
    monkeypatch.setitem(sys.modules, "uvicorn", None)  # the extra not installed
    assert main(["studio", "--no-browser"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and 'pip install "painterly-vec[studio]"' in err


def test_a_speed_without_pens_waits_for_them_and_then_counts(impressionist):
    from painterly_vec.algorithm.settings import PaintSettings
    from painterly_vec.export.pipeline import Photo
    from painterly_vec.studio.jobs import Done, Settings
    from painterly_vec.studio.outputs import plot_estimate

    photo = Photo(image=impressionist.render(), name="photo.png")
    done = Done(impressionist, Settings("id", PaintSettings(Style())), photo, max_pixels=10**8)
    assert plot_estimate(done, {"speed": "25"}) == {"lines": [], "travel": None, "pens": []}
    slow, fast = (plot_estimate(done, {"speed": speed, "pens": "2"}) for speed in ("25", "50"))
    assert slow["seconds"] > fast["seconds"] > 0


# ---- The page as a person uses it ----


def open_photo(page, photo) -> None:
    page.set_input_files("#photo-file", str(photo))
    painted(page)


def requests_to(page, part: str) -> list[str]:
    asked: list[str] = []
    page.on("request", lambda request: asked.append(request.url) if part in request.url
            else None)
    return asked


def test_clicking_each_kind_of_control_after_a_painting_shows_no_message(page, photo,
                                                                       tmp_path):
    open_photo(page, photo)
    downloads = requests_to(page, "/api/download/")
    for selector in ("#field-threshold", "#field-opacity", "#field-stroke", "#field-canvas",
                     "#field-radii", "#seed", "#work-size", "#emphasis", "#size", "#pens",
                     "#field-opacity ~ input[type=range], .field input[type=range]"):
        page.click(selector)
        page.keyboard.press("Escape")
        page.wait_for_timeout(150)
        assert page.is_hidden("#message"), (selector, page.inner_text("#message"))
    assert downloads == []
    page.screenshot(path=str(tmp_path / "clicked.png"))


def test_a_bad_value_is_told_beside_its_control_and_correcting_it_paints(page, photo,
                                                                        tmp_path):
    open_photo(page, photo)
    first = page.evaluate("studio.job")
    page.fill("#field-threshold", "-5")
    page.press("#field-threshold", "Enter")
    page.dispatch_event("#field-threshold", "change")
    problem = page.locator("#field-threshold ~ .field-error")
    wait_until(lambda: problem.is_visible())
    assert problem.inner_text() == "threshold must be between 0 and 1,000,000; you typed -5"
    assert page.get_attribute("#field-threshold", "aria-invalid") == "true"
    assert page.is_hidden("#message") and page.evaluate("studio.job") == first  # not sent
    page.screenshot(path=str(tmp_path / "bad-value.png"))
    disabled = page.evaluate("Array.from(document.querySelectorAll('#controls input, "
                             "#controls select')).filter(e => e.disabled).length")
    assert disabled == 0
    page.fill("#field-threshold", "50")
    page.dispatch_event("#field-threshold", "change")
    wait_until(lambda: page.evaluate("studio.job") != first)
    painted(page)
    assert problem.is_hidden() and page.inner_text("#status").startswith("done: ")


def test_the_controls_stay_open_while_painting_and_a_change_paints_anew(page):
    start_a_long_painting(page)
    status = page.inner_text("#status")
    assert re.fullmatch(r"painting layer \d+ of 225…( \d+ s)?", status), status
    assert not page.is_disabled("#field-threshold") and not page.is_disabled("#field-stroke")
    first = page.evaluate("studio.job")
    set_field(page, "radii", "16, 8")
    wait_until(lambda: page.evaluate("studio.job") != first)
    painted(page, 60_000)
    assert page.evaluate("studio.arrived") == [1, 2]


def test_the_menus_and_buttons_say_what_is_open(page, photo):
    open_photo(page, photo)
    assert page.evaluate("document.querySelector('#example').selectedOptions[0].text") \
        == "cat.png"
    assert page.is_disabled("button[data-download=plot]")
    assert page.is_enabled("button[data-download=svg]")
    assert page.inner_text("#command").count("painterly-vec paint") == 1
    page.fill("#pens", "2")
    page.dispatch_event("#pens", "change")
    wait_until(lambda: page.is_enabled("button[data-download=plot]"))
    assert page.inner_text("#command").count("painterly-vec paint") == 2
    labels = page.evaluate("Array.from(document.querySelectorAll('label')).map(l => "
                           "l.textContent.trim())")
    assert "emphasis map" in labels and "emphasis strength" in labels
    assert labels.count("emphasis") == 0


def test_a_phone_sees_the_painting_in_its_first_screen(browser, server, photo, tmp_path):
    context = browser.new_context(viewport={"width": 390, "height": 844})
    phone = context.new_page()
    try:
        phone.goto(server)
        phone.wait_for_selector("#fields .field", state="attached")
        phone.set_input_files("#photo-file", str(photo))
        painted(phone)
        stage = phone.locator("#stage").bounding_box()
        assert stage is not None and stage["y"] < 200 and stage["y"] + stage["height"] < 844
        assert stage["width"] > 300
        phone.screenshot(path=str(tmp_path / "phone.png"))
    finally:
        context.close()
