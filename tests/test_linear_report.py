"""The linear report: every file and section, from a small map."""

from cryothermal.studies.linear_report import linear_report


def test_linear_report_writes_everything(params, tmp_path):
    page = linear_report(tmp_path, params, speeds=[3000.0], torque_count=2, executor="serial",
                         progress="never").read_text()
    for name in ("linear_map.csv", "flagged.csv", "gain_schedule.csv", "gain_schedule_scenario.toml",
                 "sensitivities_max_power.csv", "max_power/A.csv", "figures/tornado_min_power.png",
                 "figures/schedule_scenario.png", "figures/map_margins.png"):
        assert (tmp_path / name).exists(), name
    for text in ("SIMC gain schedule", "Points below the margin targets", "averaged model", "tornado"):
        assert text in page
