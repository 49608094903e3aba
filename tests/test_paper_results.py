"""experiments/paper_results.py writers on a tiny synthetic evaluation (no recording)."""
from __future__ import annotations

import json
import os
import time

import numpy as np
import pytest

from experiments import paper_results as P

INF = float("inf")


def variant(p50: float, p25: float | None = None) -> dict:
    """Metrics of a variant at 640 px wide whose curve is 0 below 10 px, ``p25`` (fraction,
    default ``p50``) from 10 px and ``p50`` from 50 px."""
    p25 = p50 if p25 is None else p25
    curve = [0.0] * 10 + [p25] * 40 + [p50] * 51
    return {"precision_at_50px": p50, "precision_at_paper_50px": p25, "average_precision": float(np.mean(curve[1:])),
            "precision_curve": curve}


def metrics(variants: dict[str, dict], width: int = 640, seed: int = 100, name: str = "synthetic") -> dict:
    return {"bag": f"runs/bags/{name}-s{seed}-0123abcd.bag", "frames": 10, "image_size": [width, width * 9 // 16],
            "paper_threshold_px": width * 50 / 1280, "variants": variants}


def scene(values: dict[str, float], frames: dict[str, list[dict]] | None = None, width: int = 640) -> P.SceneResult:
    return P.SceneResult({100: metrics({v: variant(p) for v, p in values.items()}, width)}, frames or {})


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
    assert names == {"reid_table.md", "icvs_precision.md", "long_term.md", "distance_bins.md", "findings.md",
                     "precision_curves.png", "precision_50px.png", "distance_boxplot.png"}
    for p in written:
        assert p.stat().st_size > (3000 if p.suffix == ".png" else 100)

    reid = (tmp_path / "reid_table.md").read_text()
    ap_slt = 100 * variant(0.97)["average_precision"]
    assert f"| GRR_SLT_64 | {ap_slt:.1f} | 99.3 | - | 95.6 | - | 92.8 | {ap_slt:.1f} | 97.2 |" in reid

    icvs = (tmp_path / "icvs_precision.md").read_text()
    ap = {p: f"{100 * variant(p)['average_precision']:.1f}" for p in (0.2, 0.5, 0.7, 0.9, 0.95)}
    head = "| HEIGHT_CCF P@50px | HEIGHT_CCF P@25px (= paper's 50 px at 1280x720) | HEIGHT_CCF AP | WIDTH_CCF P@50px |"
    assert head in icvs and "640x360 images" in icvs and "not scaled" in icvs
    assert f"| corridor_corners | 20.0 | 20.0 | {ap[0.2]} | 90.0 | 90.0 | {ap[0.9]} | 95.0 | 95.0 | {ap[0.95]} | 10 |" \
        in icvs
    # same_clothes' WIDTH_CCF 50 pulls the mean down
    assert "| **mean (ICVS-style)** | 20.0 | 20.0 | " in icvs and f"| 70.0 | 70.0 | {ap[0.7]} | 95.0 |" in icvs
    assert "| paper (ICVS 2017, 11 sequences; 50 px at 1280x720) | - | 92.0 | - | - | 96.2 | - | - | 97.3 | - |" \
        in icvs  # the paper's 50 px are our 25 px
    assert "multi_crossings" in icvs.split("Not recorded yet:")[1]

    assert "Spearman rank correlation" in reid and "over 18 of 36 cells (the others not recorded yet)" in reid
    assert "Not recorded yet" in (tmp_path / "long_term.md").read_text()

    bins = (tmp_path / "distance_bins.md").read_text()
    assert "| WIDTH_GRR | 0-1 m | 2 | 0.350 | 0.350 | 0.400 |" in bins
    assert "| HEIGHT_CCF | - | 0 |" in bins

    text = (tmp_path / "findings.md").read_text()
    assert "`synthetic-s100-0123abcd`" in text
    sections = text.split("## ")[1:]
    assert sections[0].count("**reproduces**") == 1 and "HEIGHT_CCF 20.0 %" in sections[0]
    assert "precision at the paper's 50 px (P@25px here) WIDTH_GRR 95.0 %" in sections[0]
    assert "50 % target in view but none reported" in sections[0]  # HEIGHT_CCF's close-range outcome
    assert "**reproduces**" in sections[1] and "(+" in sections[1]  # SLT 97 vs ST 60 on both
    assert "**reproduces**" in sections[2]  # CCF 30 vs GRR 97 on room, 50 vs 95 on same_clothes
    assert "**reproduces**" in sections[3] and "mean error 0.27 m over 3 frames" in sections[3]
    assert "not measured yet" in sections[5] and "over 18 of 36 cells" in sections[6]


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
        m = metrics({v: variant(0.5) for v in P.SYSTEM_VARIANTS}, name=folder.name.rsplit("-", 2)[0])
        m["bag"] = f"runs/bags/{folder.name}.bag"
        (folder / "metrics.json").write_text(json.dumps(m))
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


def test_an_evaluation_without_the_image_size_is_not_complete(tmp_path):
    (tmp_path / "WIDTH_GRR.frames.csv").write_text("seq\n")
    m = metrics({"WIDTH_GRR": variant(0.5)})
    (tmp_path / "metrics.json").write_text(json.dumps(m))
    assert P.complete(tmp_path, ("WIDTH_GRR",))
    del m["image_size"]
    (tmp_path / "metrics.json").write_text(json.dumps(m))
    assert not P.complete(tmp_path, ("WIDTH_GRR",))


def test_precision_verdicts_use_the_paper_threshold_scaled_to_the_image_width(results):
    # at 50 px HEIGHT_CCF is as good as the width trackers, at the paper-equivalent 25 px it is not
    results[P.CLOSE_RANGE].metrics[100]["variants"]["HEIGHT_CCF"] = variant(0.95, 0.2)
    section = P.findings(results).split("## ")[1]
    assert "**reproduces**" in section and "HEIGHT_CCF 20.0 %; P@50px WIDTH_GRR 95.0 %, WIDTH_CCF 90.0 %, " \
        "HEIGHT_CCF 95.0 %" in section
    results[P.CLOSE_RANGE].metrics[100]["variants"]["HEIGHT_CCF"] = variant(0.2, 0.95)
    assert "**does not reproduce**" in P.findings(results).split("## ")[1]


def test_the_scaled_threshold_follows_the_image_size_of_the_metrics(results):
    assert P.scaled_px(results, ("corridor_corners",)) == "25"
    results["corridor_corners"] = scene({"WIDTH_GRR": 0.9}, width=1280)
    assert P.heads(results, ("corridor_corners",))[1] == "P@50px (= paper's 50 px at 1280x720)"
    results["same_clothes"] = scene({"WIDTH_GRR": 0.9}, width=848)
    assert P.scaled_px(results, ("corridor_corners", "same_clothes")) == "33.125/50"
    assert P.scaled_px(results, ("crowd",)) == "?"


def test_spearman_on_known_examples():
    assert P.spearman([1, 2, 3, 4], [1, 3, 2, 4]) == pytest.approx(0.8)  # 1 - 6 * 2 / (4 * 15)
    # ties: y ranks 2, 1, 3.5, 3.5, 5 -> sum dx dy 8.5, sum dx^2 10, sum dy^2 9.5
    assert P.spearman([1, 2, 3, 4, 5], [2, 1, 4, 4, 5]) == pytest.approx(8.5 / np.sqrt(95))
    assert P.spearman([3, 2, 1], [10, 20, 30]) == pytest.approx(-1.0)
    assert P.spearman([1, 2], [1, 2]) is None and P.spearman([1, 2, 3], [5, 5, 5]) is None


def test_paper_correlation_uses_the_paper_scenes_only(results):
    for i, s in enumerate(P.PAPER_SCENES[:2]):  # corridor1 and corridor2 exactly as in the paper
        results[s] = scene({v: P.PAPER_AP[v][i] / 100 for v in P.REID_VARIANTS})
        for m in results[s].metrics[100]["variants"].values():
            m["average_precision"] = m["precision_at_50px"]
    results[P.LONG_TERM] = scene({v: 0.5 for v in P.REID_VARIANTS})
    del results["room"]
    rho, n = P.paper_correlation(results)
    assert n == 18 and rho == pytest.approx(1.0)
    assert "1.00 over 18 of 36 cells (the others not recorded yet); `long_term` is not a paper scene" \
        in P.correlation_text(results)
    del results["corridor1"], results["corridor2"]
    assert P.paper_correlation(results) == (None, 0)


def test_long_term_table_and_finding(tmp_path, results):
    results[P.LONG_TERM] = scene({v: 0.6 for v in P.REID_VARIANTS} | {"GRR_SLT_64": 0.9},
                                 {"GRR_ST_64": [row(3), row(INF, reported=0)], "GRR_SLT_64": [row(3), row(4)]})
    results[P.LONG_TERM].metrics[101] = metrics(results[P.LONG_TERM].metrics[100]["variants"], seed=101)
    P.write_outputs(results, tmp_path)
    table = (tmp_path / "long_term.md").read_text()
    assert "| method | P@50px | P@25px (= paper's 50 px at 1280x720) | AP |" in table and "seeds 100, 101" in table
    assert f"| GRR_SLT_64 | 90.0 | 90.0 | {100 * variant(0.9)['average_precision']:.1f} |" in table
    section = (tmp_path / "findings.md").read_text().split("## ")[6]
    gain = 100 * (variant(0.9)["average_precision"] - variant(0.6)["average_precision"])
    assert section.startswith("6. Long-term samples") and "**reproduces**" in section and f"(+{gain:.1f})" in section
    assert "GRR_ST_64 on long_term: of 2 frames 50 % right" in section and "timeline `om`" in section
    results[P.LONG_TERM].metrics[100]["variants"]["GRR_SLT_64"] = variant(0.65)
    results[P.LONG_TERM].metrics[101]["variants"]["GRR_SLT_64"] = variant(0.65)
    assert "**does not reproduce**" in P.findings(results).split("## ")[6]
    # not a paper scene: the Re-ID table and its correlation ignore it
    assert P.paper_correlation(results)[1] == 18 and "long_term" not in P.reid_table(results).split("\n\n")[1]


def test_write_prints_the_rank_correlation(monkeypatch, capsys, results):
    monkeypatch.setattr(P, "load_results", lambda scenes, seeds: results)
    monkeypatch.setattr(P, "write_outputs", lambda r: [])
    assert P.main(["write"]) == 0
    assert "Spearman rank correlation" in capsys.readouterr().out
