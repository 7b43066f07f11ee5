"""Batches of photographs on one process, local workers and a Dask cluster: the same bytes."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import skimage.io

from painterly_vec.algorithm.settings import PaintSettings
from painterly_vec.batch.inputs import collect_images
from painterly_vec.batch.tasks import paint_many
from painterly_vec.cli import main
from painterly_vec.errors import OptionError, StyleError
from painterly_vec.export.options import OutputOptions
from painterly_vec.run.engine import Engine, WorkerDied

from .conftest import small_photo
from .limited import assert_one_line_error, run_limited
from .test_hostile import png_claiming

NAMES = ("astronaut", "chelsea", "coffee", "rocket")
EXPRESSIONIST_5 = PaintSettings.parse("expressionist", seed=5)


@pytest.fixture(scope="module")
def photos(tmp_path_factory) -> Path:
    folder = tmp_path_factory.mktemp("photos")
    for name in NAMES:
        skimage.io.imsave(folder / f"{name}.png", small_photo(name, 64), check_contrast=False)
    return folder


def outputs(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def run(*argv: str) -> int:
    return main(["batch", *argv, "-q"])


@pytest.fixture(scope="module")
def one_process(photos, tmp_path_factory) -> dict[str, bytes]:
    out = tmp_path_factory.mktemp("one") / "out"
    assert run(str(photos), "-o", str(out), "--png", "--json", "--workers", "1",
               "--style", "expressionist", "--seed", "5") == 0
    return outputs(out)


def test_one_process_writes_every_output(one_process):
    assert sorted(one_process) == sorted(f"{n}.{k}" for n in NAMES for k in ("svg", "png",
                                                                              "json"))
    assert all(one_process[f"{n}.svg"].startswith(b"<?xml") for n in NAMES)


def test_two_local_workers_give_the_same_bytes(photos, one_process, tmp_path):
    out = tmp_path / "out"
    assert run(str(photos / "*.png"), "-o", str(out), "--png", "--json", "--workers", "2",
               "--style", "expressionist", "--seed", "5") == 0
    assert outputs(out) == one_process


def test_a_dask_cluster_gives_the_same_bytes(photos, one_process, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address="127.0.0.1:0") as cluster:
        out = tmp_path / "out"
        assert run(str(photos), "-o", str(out), "--png", "--json", "--scheduler",
                   cluster.scheduler_address, "--style", "expressionist", "--seed", "5") == 0
        assert outputs(out) == one_process
        # A client the caller brings, as a notebook would.
        with distributed.Client(cluster, set_as_default=False) as client:
            report = paint_many([photos / "chelsea.png"], EXPRESSIONIST_5, png=True, json=True,
                                out_dir=tmp_path / "client", executor=client)
        assert report.count("painted") == 1
        assert outputs(tmp_path / "client") == {k: v for k, v in one_process.items()
                                                if k.startswith("chelsea.")}


def test_a_failing_image_is_one_line_and_the_batch_goes_on(photos, tmp_path, capsys):
    bad = tmp_path / "in"
    bad.mkdir()
    (bad / "broken.png").write_bytes(b"\x89PNG\r\n\x1a\n but nothing more")
    skimage.io.imsave(bad / "good.png", small_photo("coffee", 48), check_contrast=False)
    code = main(["batch", str(bad), "-o", str(tmp_path / "out"), "--workers", "2"])
    err = capsys.readouterr().err
    assert code == 1
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["good.svg"]
    lines = err.strip().splitlines()
    assert len(lines) == 2 and "Traceback" not in err
    assert "broken.png" in lines[0] and "error" in lines[0]
    assert "1 painted, 0 skipped (outputs exist), 1 failed" in lines[1]


def test_a_stopped_batch_goes_on_where_it_was(photos, one_process, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    for name in ("astronaut", "coffee"):  # finished before the stop
        for kind in ("svg", "png", "json"):
            (out / f"{name}.{kind}").write_bytes(one_process[f"{name}.{kind}"])
    (out / "rocket.svg").write_bytes(b"from a run that did not write rocket.png")
    report = paint_many([photos], EXPRESSIONIST_5, png=True, json=True, out_dir=out,
                        workers=1)
    status = {r.source.stem: r.status for r in report.results}
    assert status == {"astronaut": "skipped", "coffee": "skipped", "chelsea": "painted",
                      "rocket": "painted"}
    assert outputs(out) == one_process
    forced = paint_many([photos / "coffee.png"], EXPRESSIONIST_5, out_dir=out,
                        workers=1, force=True)
    assert forced.count("painted") == 1


def test_inputs_of_one_name_are_refused_up_front(photos, tmp_path, capsys):
    other = tmp_path / "other"
    other.mkdir()
    (other / "coffee.jpg").write_bytes((photos / "coffee.png").read_bytes())
    with pytest.raises(OptionError, match="same name"):
        collect_images([photos, other / "coffee.jpg"])
    assert run(str(photos), str(other), "-o", str(tmp_path / "out")) == 2
    assert "same name" in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_outputs_never_overwrite_an_input(tmp_path, capsys):
    skimage.io.imsave(tmp_path / "photo.png", small_photo("coffee", 32), check_contrast=False)
    before = (tmp_path / "photo.png").read_bytes()
    assert main(["batch", str(tmp_path / "photo.png"), "-o", str(tmp_path), "--png"]) == 2
    assert "over an input" in capsys.readouterr().err
    assert (tmp_path / "photo.png").read_bytes() == before


def test_missing_inputs_and_bad_engine_options_are_one_line(tmp_path, capsys):
    assert run(str(tmp_path / "nothing*.png"), "-o", str(tmp_path / "o")) == 1
    assert "no images match" in capsys.readouterr().err
    assert run(str(tmp_path), "-o", str(tmp_path / "o"), "--workers", "0") == 2
    assert "--workers 0 must be from 1 to 4,096" in capsys.readouterr().err
    assert run(str(tmp_path), "-o", str(tmp_path / "o"), "--workers", "2", "--scheduler",
               "tcp://127.0.0.1:1") == 2


def die_once(marker: str, value: int) -> int:
    """A task whose first try kills its worker process, as a lost machine would."""
    if not os.path.exists(marker):
        Path(marker).touch()
        os._exit(9)
    return value * value


def always_die(value: int) -> int:
    os._exit(9)


def test_a_task_whose_worker_died_is_tried_again(tmp_path):
    marker = str(tmp_path / "died")
    with Engine(workers=2) as engine:
        outcomes = {o.key: o for o in engine.run(die_once, [(n, (marker, n)) for n in range(5)])}
        assert os.path.exists(marker)
        assert {k: o.result for k, o in outcomes.items()} == {n: n * n for n in range(5)}
        lost = list(engine.run(always_die, [("x", (1,))]))
    assert isinstance(lost[0].error, WorkerDied)


def test_ctrl_c_stops_the_workers_and_keeps_finished_outputs(tmp_path):
    many = tmp_path / "many"
    many.mkdir()
    for n in range(24):  # enough work (a second or more) that the stop comes before the end
        photo = small_photo(NAMES[n % 4], 320)
        skimage.io.imsave(many / f"{n:02d}.png", photo if n < 4 else photo[:, ::-1] // (n - 2),
                          check_contrast=False)
    out = tmp_path / "out"
    script = (f"import sys; from painterly_vec.cli import main; sys.exit(main(['batch', "
              f"{str(many)!r}, '-o', {str(out)!r}, '--workers', '2', '-q']))")
    child = subprocess.Popen([sys.executable, "-c", script], stderr=subprocess.PIPE,
                             start_new_session=True)
    # Stop it once the first image is written, like a user pressing Ctrl-C.
    for _ in range(600):
        if out.is_dir() and any(p.suffix == ".svg" for p in out.iterdir()):
            break
        if child.poll() is not None:
            break
        time.sleep(0.02)
    os.killpg(child.pid, signal.SIGINT)
    _, err = child.communicate(timeout=60)
    assert child.returncode == 130
    assert 0 < len(list(out.iterdir())) < 24
    assert b"Traceback" not in err
    for path in out.iterdir():
        assert not path.name.endswith(".tmp")
        assert path.read_bytes().rstrip().endswith(b"</svg>")


def test_a_huge_declared_image_fails_alone_within_the_memory_limit(photos, tmp_path):
    folder = tmp_path / "in"
    folder.mkdir()
    (folder / "bomb.png").write_bytes(png_claiming(30000, 30000))
    (folder / "coffee.png").write_bytes((photos / "coffee.png").read_bytes())
    out = tmp_path / "out"
    results = run_limited([["batch", str(folder), "-o", str(out), "--workers", "1", "-q"],
                           ["batch", str(folder), "-o", str(tmp_path / "small"), "--workers",
                            "1", "-q", "--max-pixels", "1000"]], tmp_path, budget=10)
    assert_one_line_error(results[0], 1, "bomb.png", "30000 x 30000", "--max-pixels")
    assert sorted(p.name for p in out.iterdir()) == ["coffee.svg"]
    # A smaller budget holds the photo back too (64 x 43 pixels), before it is decoded.
    assert results[1]["code"] == 1 and "coffee.png" in results[1]["stderr"]


def test_a_file_too_large_for_the_budget_is_not_read(tmp_path):
    big = tmp_path / "big.png"
    with big.open("wb") as file:
        file.truncate(8 * 1000 + (16 << 20) + 1)  # sparse: no disk, yet over the limit
    report = paint_many([big], out_dir=tmp_path / "out", workers=1,
                        options=OutputOptions(max_pixels=1000))
    assert report.failed == 1 and "MiB" in report.results[0].error


def test_a_dask_task_whose_worker_died_runs_on_another(tmp_path):
    distributed = pytest.importorskip("distributed")
    marker = str(tmp_path / "died")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address="127.0.0.1:0") as cluster, \
            distributed.Client(cluster, set_as_default=False) as client, \
            Engine(executor=client) as engine:
        outcomes = {o.key: o.result for o in engine.run(die_once, [(n, (marker, n))
                                                                    for n in range(4)])}
    assert os.path.exists(marker)
    assert outcomes == {n: n * n for n in range(4)}


def test_an_executor_of_the_callers_is_kept_busy_and_its_broken_pool_reported(tmp_path):
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    context = multiprocessing.get_context("forkserver")
    with ProcessPoolExecutor(3, mp_context=context) as pool:
        assert Engine(executor=pool).workers == 3  # tasks in flight: twice that
        outcomes = list(Engine(executor=pool).run(always_die, [(n, (n,)) for n in range(4)]))
    assert len(outcomes) == 4
    assert all(isinstance(o.error, WorkerDied) for o in outcomes)


@pytest.fixture(scope="module")
def masks(photos, tmp_path_factory) -> Path:
    """Hand-painted maps of three of the photos, of two types and one of another shape; rocket
    has none."""
    import cv2
    import numpy as np

    folder = tmp_path_factory.mktemp("masks")
    face = cv2.imread(str(Path(__file__).parent / "data" / "emphasis-mask.png"),
                      cv2.IMREAD_GRAYSCALE)
    cv2.imwrite(str(folder / "astronaut.png"), cv2.resize(face, (64, 64)))
    ramp = np.tile(np.linspace(0, 255, 40).astype(np.uint8), (30, 1))
    cv2.imwrite(str(folder / "chelsea.jpg"), ramp)  # another shape: stretched, as paint does
    cv2.imwrite(str(folder / "coffee.png"), np.dstack([ramp] * 3 + [255 - ramp]))
    return folder


@pytest.fixture(scope="module")
def painted_one_by_one(photos, masks, tmp_path_factory) -> dict[str, bytes]:
    """What paint --emphasis MAP writes for each photo that has a map."""
    out = tmp_path_factory.mktemp("paint")
    for name, suffix in (("astronaut", "png"), ("chelsea", "jpg"), ("coffee", "png")):
        assert main(["paint", str(photos / f"{name}.png"), "-o", str(out / f"{name}.svg"),
                     "--json", str(out / f"{name}.json"), "--seed", "3", "-q",
                     "--emphasis", str(masks / f"{name}.{suffix}")]) == 0
    return outputs(out)


@pytest.mark.parametrize("workers", ["1", "2"])
def test_a_folder_of_maps_paints_each_image_as_paint_does(photos, masks, painted_one_by_one,
                                                          workers, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["batch", str(photos), "-o", str(out), "--json", "--seed", "3", "-q",
                 "--workers", workers, "--emphasis", str(masks)])
    err = capsys.readouterr().err
    assert outputs(out) == painted_one_by_one
    assert code == 1 and err.count("\n") == 1 and "Traceback" not in err, err
    assert "rocket.png: no emphasis map " in err and repr(str(masks / "rocket.*")) in err
    assert "--emphasis folder" in err


def test_a_folder_of_maps_that_cannot_be_used_is_refused_up_front(photos, masks, tmp_path,
                                                                   capsys):
    out = tmp_path / "out"
    cases = [(tmp_path / "nowhere", "does not exist"), (masks / "chelsea.jpg", "is a file"),
             (photos, "holds the input")]
    for given, words in cases:
        assert run(str(photos), "-o", str(out), "--emphasis", str(given)) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and f"--emphasis {str(given)!r}" in err, err
        assert words in err, err
    twice = tmp_path / "twice"
    twice.mkdir()
    for name in ("coffee.png", "coffee.jpg"):
        (twice / name).write_bytes((masks / "coffee.png").read_bytes())
    assert run(str(photos / "coffee.png"), "-o", str(out), "--emphasis", str(twice)) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "are both maps of" in err and "coffee.jpg" in err, err
    with pytest.raises(OptionError, match=r"emphasis = 'map.png' must be 'auto' or a folder "
                                          r"of emphasis maps .*; it does not exist"):
        paint_many([], PaintSettings(emphasis="map.png"), out_dir=tmp_path / "never")
    assert not out.exists()


def test_a_style_alone_paints_as_its_settings_do(tmp_path):
    photo = tmp_path / "grey.png"
    skimage.io.imsave(photo, small_photo("coffee", 48), check_contrast=False)
    by_name = paint_many([photo], "pointillist", out_dir=tmp_path / "name", workers=1)
    settings = paint_many([photo], PaintSettings.parse("pointillist"), out_dir=tmp_path / "all",
                          workers=1)
    assert by_name.count("painted") == settings.count("painted") == 1
    assert outputs(tmp_path / "name") == outputs(tmp_path / "all")
    assert (tmp_path / "all" / "grey.svg").read_bytes() != \
        paint_many([photo], out_dir=tmp_path / "default", workers=1).results[0] \
        .outputs[0].read_bytes()
    with pytest.raises(OptionError, match="strokes = 200 applies to one photo"):
        paint_many([photo], PaintSettings(strokes=200), out_dir=tmp_path / "never")
    with pytest.raises(StyleError, match="unknown style ''"):
        paint_many([photo], "", out_dir=tmp_path / "never")
    assert not (tmp_path / "never").exists()


def test_a_map_over_the_budget_fails_its_image_alone_within_the_memory_limit(photos,
                                                                              tmp_path):
    maps = tmp_path / "maps"
    maps.mkdir()
    (maps / "astronaut.png").write_bytes(png_claiming(30000, 30000))  # refused by its header
    with (maps / "coffee.png").open("wb") as file:  # sparse: no disk, over the byte budget
        file.truncate(8 * 5000 + (16 << 20) + 1)
    out = tmp_path / "out"
    [result] = run_limited([["batch", str(photos / "astronaut.png"), str(photos / "coffee.png"),
                             "-o", str(out), "--workers", "1", "-q", "--max-pixels", "5000",
                             "--emphasis", str(maps)]], tmp_path, budget=10)
    lines = result["stderr"].strip().splitlines()
    assert result["code"] == 1 and len(lines) == 2 and "Traceback" not in result["stderr"]
    assert "emphasis map" in lines[0] and "30000 x 30000" in lines[0], lines
    assert "emphasis map" in lines[1] and "coffee.png' is 16 MiB" in lines[1], lines
    assert not out.exists() or not any(out.iterdir())


def test_what_was_done_to_a_photo_is_a_note_as_paint_says_it(tmp_path, capsys):
    folder = tmp_path / "in"
    folder.mkdir()
    skimage.io.imsave(folder / "grey.png", small_photo("camera", 48), check_contrast=False)
    skimage.io.imsave(folder / "colour.png", small_photo("astronaut", 48), check_contrast=False)
    assert main(["batch", str(folder), "-o", str(tmp_path / "out"), "--workers", "1"]) == 0
    notes = [line for line in capsys.readouterr().err.splitlines() if ": note: " in line]
    assert notes == [f"painterly-vec: note: {folder / 'grey.png'}: grey, painted as RGB"]
    assert main(["batch", str(folder), "-o", str(tmp_path / "again"), "--workers", "1",
                 "-q"]) == 0
    assert capsys.readouterr().err == ""
