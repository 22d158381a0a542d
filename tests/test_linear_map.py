"""The linear map study: on the executor with checkpoints, margins and a SIMC schedule per point."""

import numpy as np

from cryothermal.studies.linear_map import flagged, linear_map


def test_linear_map_two_points_resumes(params, tmp_path):
    cp = tmp_path / "linear_map.checkpoint.jsonl"
    df = linear_map(params, [3000.0], torque_count=2, executor="serial", progress="never", checkpoint=cp)
    assert list(df["status"]) == ["ok", "ok"]
    # every closed-loop eigenvalue stable, the slowest one the CO2 vessel's (hours)
    eig = df[[c for c in df.columns if c.startswith("eig_re_")]].to_numpy()
    assert np.all(eig < 0.0) and np.all(df["slow_tau"] > 3600.0)
    # the SIMC schedule keeps every tuned loop above the margin targets
    for act in ("g_r", "x_OCV", "V_c"):
        assert np.all(df[f"sched_pm_{act}"] > 30.0) and np.all(df[f"sched_flag_{act}"] == 0.0)
    assert flagged(df, "sched_").empty
    again = linear_map(params, [3000.0], torque_count=2, executor="serial", progress="never",
                       checkpoint=cp, resume=True)
    assert again.attrs["checkpoint"]["reused"] == 2
    assert np.allclose(again["pm_g_r"], df["pm_g_r"])
