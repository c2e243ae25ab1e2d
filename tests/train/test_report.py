"""The paper-figure table: what it judges, on which seeds."""

from train.report import PAPER_ROWS, paper_table


def _record(**metrics):
    base = {key: 0.0 for _, key, *_ in PAPER_ROWS["paper-pulse-floor"]}
    base.update(success=1.0, mean_speed_scan_mps=0.06)
    base.update(metrics)
    return {"policy": "pid", "scenario": "paper-pulse-floor", "seed": 0, "metrics": base}


def _row(table, label):
    return next(line for line in table.splitlines() if line.startswith(f"| {label}"))


def test_tracking_error_is_judged_on_the_scan_segments():
    """Fig. 8's 6 mm is judged on ``max_tracking_error_scan_mm``; the whole run's maximum (the
    corners, where p_ref runs on while the robot turns in place) is shown, not judged."""
    good = _record(max_tracking_error_scan_mm=5.0, max_tracking_error_mm=95.0)
    table, ok = paper_table("paper-pulse-floor", [good])
    assert ok and _row(table, "max tracking error on scan").endswith("| yes |")
    assert _row(table, "max tracking error, whole run").endswith("| — |")
    assert "| 95.000 |" in _row(table, "max tracking error, whole run")  # the worst seed shown
    lagging = _record(max_tracking_error_scan_mm=6.5)
    table, ok = paper_table("paper-pulse-floor", [good, lagging])
    assert not ok  # one seed out of bounds fails the row
    assert _row(table, "max tracking error on scan").endswith("| NO |")  # not a known one
    assert "| 6.500 |" in _row(table, "max tracking error on scan")


def test_scenarios_without_paper_figures_have_no_table():
    assert paper_table("wall-pulse", [_record()]) == ("", True)


def test_a_new_failure_reads_NO_and_a_documented_one_NO_known():
    # 0.06 +- 0.005 missed: not a known deviation
    fast = _record(max_tracking_error_scan_mm=3.0, mean_speed_scan_mps=0.07)
    table, ok = paper_table("paper-pulse-floor", [fast])
    assert not ok and _row(table, "mean speed on scan").endswith("| NO |")


def _sawtooth(**metrics):
    base = {key: 0.0 for _, key, *_ in PAPER_ROWS["paper-sawtooth-ceiling"]}
    base.update(success=1.0, mean_adhesion_ref_N=36.0, mean_throttle=0.64,
                max_tracking_error_scan_mm=3.0)
    base.update(metrics)
    return {"policy": "pid", "scenario": "paper-sawtooth-ceiling", "seed": 0, "metrics": base}


def test_first_throttle_peak_is_judged_against_the_papers_70_percent():
    table, ok = paper_table("paper-sawtooth-ceiling", [_sawtooth(first_peak_throttle=0.71)])
    assert ok and _row(table, "first throttle peak").endswith("| yes |")
    # 0.650 (fidelity="ideal": no start-up transient): 0.05 short of 0.70 +- 0.03
    table, ok = paper_table("paper-sawtooth-ceiling", [_sawtooth(first_peak_throttle=0.65)])
    assert not ok and _row(table, "first throttle peak").endswith("| NO (known) |")
