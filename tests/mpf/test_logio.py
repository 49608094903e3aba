import csv
import json
import os

import pytest

from mpf.logio import CsvLog, write_json_atomic


def test_csv_log_rows_are_readable_before_close_and_refuse_unknown_columns(tmp_path):
    path = tmp_path / "log.csv"
    log = CsvLog(path, ["t", "x", "flag"])
    log.write({"t": 0.5, "x": None, "flag": True})
    log.write({"t": float("nan"), "x": 2})
    rows = list(csv.DictReader(open(path)))  # not closed yet: rows already on disk
    assert rows == [{"t": "0.500000", "x": "", "flag": "1"}, {"t": "", "x": "2", "flag": ""}]
    with pytest.raises(KeyError, match="zzz"):
        log.write({"zzz": 1})
    log.close()
    with pytest.raises(FileExistsError):
        CsvLog(path, ["t"])


def test_json_is_replaced_atomically_and_readable_by_others(tmp_path):
    path = tmp_path / "m.json"
    write_json_atomic(path, {"a": 1})
    write_json_atomic(path, {"a": 2})
    assert json.loads(path.read_text()) == {"a": 2}
    assert oct(os.stat(path).st_mode & 0o777) == "0o644"
    with pytest.raises(ValueError):
        write_json_atomic(path, {"a": float("nan")})
    assert json.loads(path.read_text()) == {"a": 2}
    assert [p.name for p in tmp_path.iterdir()] == ["m.json"]
