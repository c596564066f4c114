"""The render benchmark runs (small sizes) and reports every figure it claims."""

import importlib.util
import pathlib

BENCH = pathlib.Path(__file__).resolve().parents[1] / "benchmarks" / "bench_render.py"


def test_render_benchmark_runs_quick(capsys):
    spec = importlib.util.spec_from_file_location("relcourse_bench_render", BENCH)
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    res = bench.main(["--quick"])
    expected = {"inertial_512_s", "inertial_256_s", "born_rigid_ratio_to_inertial",
                "memory_1024_mb", "speedup_over_peer", "explore_camera_step_s"}
    assert expected <= set(res)
    assert all(v > 0 for v in res.values())
    assert res["speedup_over_peer"] > 5          # even tiny and loaded: far ahead
    out = capsys.readouterr().out
    assert "goal" in out and "machine:" in out
