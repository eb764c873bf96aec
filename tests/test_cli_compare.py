"""``magspring compare`` through the real CLI entry point."""

from __future__ import annotations

import json

from magspring.cli import main
from magspring.roads import iso8608_profile, write_profile


def test_compare_covers_the_requested_duration_at_highway_speed(capsys):
    # the default synthetic road is long enough for --duration at any speed (2 km is 55 s at 130 km/h)
    assert main(["compare", "--iso", "C", "--speed", "130km/h", "--duration", "60", "--baselines", "linear",
                 "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["duration_s"] == 60.0 and out["road_bound_W"] > 0
    assert set(out["suspensions"]) == {"magnetic", "linear"}
    for row in out["suspensions"].values():
        assert row["status"] == "ok"
        for key in ("mean_total_dissipation_W", "tyre_liftoff_events", "bump_stop_events"):
            assert key in row, key
        # the road bound caps the total dissipation of any suspension (within the 60 s record's scatter)
        assert 0 < row["mean_total_dissipation_W"] < 1.3 * out["road_bound_W"]


def test_compare_refuses_a_road_file_shorter_than_the_duration(tmp_path, capsys):
    f = tmp_path / "short.csv"
    write_profile(iso8608_profile("C", length=300.0, dx=0.05, seed=1), f)
    assert main(["compare", "--road", str(f), "--speed", "100km/h", "--duration", "60"]) != 0
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("magspring: error: ")
    assert "shorter than the requested duration 60 s" in err[0] and "1668 m" in err[0]
