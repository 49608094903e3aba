"""experiments/paper_results.py writers on a tiny synthetic evaluation (no recording)."""
from __future__ import annotations

import json
import os
import time

import numpy as np
import pytest

from experiments import paper_results as P

INF = float("inf")


def variant(p50: float) -> dict:
    """Metrics of a variant whose curve is 0 below 10 px and ``p50`` (fraction) from 10 px."""
    curve = [0.0] * 10 + [p50] * 91
    return {"precision_at_50px": p50, "average_precision": float(np.mean(curve[1:])), "precision_curve": curve}


def scene(values: dict[str, float], frames: dict[str, list[dict]] | None = None) -> P.SceneResult:
    return P.SceneResult({100: {"bag": "runs/bags/synthetic-s100-0123abcd.bag", "frames": 10,
                                "variants": {v: variant(p) for v, p in values.items()}}}, frames or {})


def row(err: float, in_view: int = 1, reported: int = 1, true_m: str = "", est_m: str = "") -> dict:
    return {"centre_error_px": str(err), "in_view": str(in_view), "reported": str(reported),
            "true_m": true_m, "estimated_m": est_m}


@pytest.fixture
def results() -> dict[str, P.SceneResult]:
    systems = {"HEIGHT_CCF": 0.2, "WIDTH_CCF": 0.9, "WIDTH_GRR": 0.95}
    reid = {v: (0.3 if v.startswith("CCF") else 0.6) for v in P.REID_VARIANTS} | {"GRR_SLT_64": 0.97}
    sweep_rows = [row(5, true_m="0.8", est_m="1.1"), row(5, true_m="0.9", est_m="1.3"),
                  row(5, true_m="3.2", est_m="3.3"), row(5)]
    return {
        P.CLOSE_RANGE: scene(systems, {"HEIGHT_CCF": [row(INF, reported=0), row(3)],
                                       "WIDTH_GRR": [row(3), row(4)]}),
        "same_clothes": scene(systems | {"WIDTH_CCF": 0.5}),
        "corridor_corners": scene(systems),
        "room": scene(reid), "corridor1": scene(reid),
        P.DISTANCE_SCENE: scene({"WIDTH_GRR": 1.0, "HEIGHT_CCF": 0.0},
                                {"WIDTH_GRR": sweep_rows, "HEIGHT_CCF": [row(INF, reported=0)]}),
    }


def test_breakdown_counts_each_outcome():
    rows = [row(10), row(80), row(INF, reported=0), row(INF, in_view=0),
            row(0, in_view=0, reported=0)]
    assert P.breakdown(rows) == {"frames": 5, "ok": 2, "off": 1, "missed": 1, "false": 1}


def test_timeline_shows_the_worst_outcome_of_each_slice():
    rows = [row(10)] * 4 + [row(80), row(10)] + [row(INF, reported=0)] * 2 + [row(INF, in_view=0)] * 2
    assert P.timeline(rows, width=5) == "ooxmf"
    assert P.timeline(rows, width=100) == "ooooxommff"


def test_distance_errors_bin_the_true_distance():
    bins = P.distance_errors([row(1, true_m="0.8", est_m="1.1"), row(1, true_m="3.2", est_m="3.0"), row(1)])
    assert sorted(bins) == [0, 3]
    assert bins[0] == pytest.approx([0.3]) and bins[3] == pytest.approx([0.2])


def test_writers_produce_tables_plots_and_findings(tmp_path, results):
    written = P.write_outputs(results, tmp_path)
    names = {p.name for p in written}
    assert names == {"reid_table.md", "icvs_precision.md", "distance_bins.md", "findings.md",
                     "precision_curves.png", "precision_50px.png", "distance_boxplot.png"}
    for p in written:
        assert p.stat().st_size > (3000 if p.suffix == ".png" else 100)

    reid = (tmp_path / "reid_table.md").read_text()
    ap_slt = 100 * variant(0.97)["average_precision"]
    assert f"| GRR_SLT_64 | {ap_slt:.1f} | 99.3 | - | 95.6 | - | 92.8 | {ap_slt:.1f} | 97.2 |" in reid

    icvs = (tmp_path / "icvs_precision.md").read_text()
    assert "| corridor_corners | 20.0 | 90.0 | 95.0 |" in icvs
    assert "| **mean (ICVS-style)** | 20.0 | 70.0 | 95.0 |" in icvs  # same_clothes' WIDTH_CCF 50 pulls it down
    assert "| paper (ICVS 2017, 11 sequences) | 92.0 | 96.2 | 97.3 |" in icvs
    assert "multi_crossings" in icvs.split("Not recorded yet:")[1]

    bins = (tmp_path / "distance_bins.md").read_text()
    assert "| WIDTH_GRR | 0-1 m | 2 | 0.350 | 0.350 | 0.400 |" in bins
    assert "| HEIGHT_CCF | - | 0 |" in bins

    text = (tmp_path / "findings.md").read_text()
    assert "`synthetic-s100-0123abcd`" in text
    sections = text.split("## ")[1:]
    assert sections[0].count("**reproduces**") == 1 and "HEIGHT_CCF 20.0 %" in sections[0]
    assert "50 % target in view but none reported" in sections[0]  # HEIGHT_CCF's close-range outcome
    assert "**reproduces**" in sections[1] and "(+" in sections[1]  # SLT 97 vs ST 60 on both
    assert "**reproduces**" in sections[2]  # CCF 30 vs GRR 97 on room, 50 vs 95 on same_clothes
    assert "**reproduces**" in sections[3] and "mean error 0.27 m over 3 frames" in sections[3]


def test_findings_say_when_a_finding_does_not_reproduce(tmp_path, results):
    results["room"] = scene({v: 0.9 for v in P.REID_VARIANTS})  # CCF as good as GRR, no SLT gain
    # mean error 0.24 m, but the 0-1 m bin's median is 0.6 m; the 8 m frame is outside the paper's range
    results[P.DISTANCE_SCENE].frames["WIDTH_GRR"] = [
        row(5, true_m=t, est_m=e) for t, e in [("0.6", "1.2"), ("0.7", "1.3"), ("2", "2"), ("3", "3"), ("4", "4"),
                                               ("8", "12")]]
    sections = P.findings(results).split("## ")[1:]
    assert "**partly reproduces**" in sections[1] and "(+0.0)" in sections[1]  # corridor1 still gains
    assert "**partly reproduces**" in sections[2]  # same_clothes still separates CCF from GRR
    results["same_clothes"] = scene({"HEIGHT_CCF": 0.2, "WIDTH_CCF": 0.95, "WIDTH_GRR": 0.95})
    assert "**does not reproduce**" in P.findings(results).split("## ")[3]
    assert "**partly reproduces**" in sections[3] and "mean error 0.24 m over 5 frames" in sections[3]
    assert "0-1 m (0.60)" in sections[3] and "2 frames below 1 m" in sections[3]
    del results[P.DISTANCE_SCENE]
    assert "not measured yet" in P.findings(results).split("## ")[4]


def test_only_evaluation_seeds_are_accepted():
    with pytest.raises(SystemExit):
        P.main(["write", "--seeds", "0"])


def test_results_fall_back_to_the_newest_evaluation_of_an_older_scene_version(tmp_path, monkeypatch):
    monkeypatch.setattr(P, "EVAL_DIR", tmp_path)
    monkeypatch.setattr(P, "current_bag", lambda scene, seed: None)  # the scene file was edited since
    header = "seq,stamp,in_view,reported,is_target,centre_error_px,true_m,estimated_m\n0,0.0,1,1,1,3.0,,\n"
    for age, digest in [(30, "aaaa0000"), (20, "bbbb1111"), (10, "cccc2222")]:
        folder = tmp_path / f"{P.CLOSE_RANGE}-s100-{digest}"
        folder.mkdir()
        for v in P.SYSTEM_VARIANTS[: None if digest != "cccc2222" else 1]:  # the newest is incomplete
            (folder / f"{v}.frames.csv").write_text(header)
        metrics = {"bag": f"runs/bags/{folder.name}.bag", "frames": 1,
                   "variants": {v: variant(0.5) for v in P.SYSTEM_VARIANTS}}
        (folder / "metrics.json").write_text(json.dumps(metrics))
        os.utime(folder / "metrics.json", (time.time() - age, time.time() - age))
    assert P.latest_evaluation(P.CLOSE_RANGE, 100) == (tmp_path / f"{P.CLOSE_RANGE}-s100-bbbb1111", False)
    results = P.load_results((P.CLOSE_RANGE, "room"), (100, 101))
    assert list(results) == [P.CLOSE_RANGE] and results[P.CLOSE_RANGE].older == {100}
    assert len(results[P.CLOSE_RANGE].frames["WIDTH_GRR"]) == 1
    assert f"`{P.CLOSE_RANGE}-s100-bbbb1111`*" in P.findings(results)


def test_seeds_note_names_the_seeds_of_each_scene_when_they_differ(results):
    results["room"].metrics[101] = results["room"].metrics[100]
    assert P.seeds_note(results, ("room",)) == "seeds 100, 101, mean over seeds"
    assert P.seeds_note(results, ("room", "corridor1")) == (
        "seeds 100, 101, mean over seeds (per scene: room 100, 101; corridor1 100)")
