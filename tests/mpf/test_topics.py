from types import SimpleNamespace

import numpy as np
import pytest

from mpf.backends.topics import (DETECTION_FIELDS, GT_BOX_FIELDS, detections_to_rows, pack_rows,
                                 rows_to_detections, unpack_rows)
from mpf.types import Detection


def _message(body):
    fields = [SimpleNamespace(name=n, offset=o, datatype=d, count=c) for n, o, d, c in body["fields"]]
    return SimpleNamespace(**{**body, "fields": fields})


def test_detections_round_trip_through_pointcloud2_rows():
    keypoints = np.array([[320.0, 90.0, 1.0], [300.0, 340.0, 1.0], [0.0, 0.0, 0.0]])
    dets = [Detection(np.array([10.0, 20.0, 110.5, 300.25]), 0.91, keypoints),
            Detection(np.array([400.0, 50.0, 450.0, 200.0]), 0.75, None)]
    back = rows_to_detections(unpack_rows(_message(pack_rows(detections_to_rows(dets), DETECTION_FIELDS)),
                                          DETECTION_FIELDS))
    assert len(back) == 2
    np.testing.assert_allclose(back[0].box, dets[0].box)
    np.testing.assert_allclose(back[0].keypoints, keypoints)
    assert back[0].score == pytest.approx(0.91, abs=1e-6)
    assert back[1].keypoints is None


def test_unpack_reads_fields_by_name_and_rejects_bad_messages():
    rows = np.arange(12, dtype=np.float32).reshape(2, 6)
    body = pack_rows(rows, GT_BOX_FIELDS)
    body["fields"] = list(reversed(body["fields"]))      # order of the field list is irrelevant
    np.testing.assert_array_equal(unpack_rows(_message(body), GT_BOX_FIELDS), rows)
    with pytest.raises(ValueError, match="lacks fields"):
        unpack_rows(_message(pack_rows(rows[:, :5], GT_BOX_FIELDS[:5])), GT_BOX_FIELDS)
    short = dict(body, data=body["data"][:-4])
    with pytest.raises(ValueError, match="bytes"):
        unpack_rows(_message(short), GT_BOX_FIELDS)
