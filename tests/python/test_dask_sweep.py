"""The Dask driver of `cosim sweep` (python -m cosim_dask): a sweep of 16 points run on a
2-worker LocalCluster gives the table `cosim sweep` writes on one machine, row for row
and bit for bit in every column but the wall time, and so does a sweep whose factors set
several parameters each ([[factor.set]]); with `--scheduler` it runs on a cluster that
is already up."""

import subprocess
import sys
from pathlib import Path

import pytest
from dask.distributed import LocalCluster

ROOT = Path(__file__).resolve().parents[2]
COSIM = ROOT / "target" / "release" / "cosim"
sys.path.insert(0, str(ROOT))
import cosim_dask.__main__ as driver  # noqa: E402

SWEEP = """
scenario = "fixed-spring-damper"
stop = 1.5
[[factor]]
name = "controller.model.m2"
levels = [0.25, 0.5, 0.75, 1.0]
[[factor]]
name = "controller.kEnv"
range = [3e5, 3e6]
count = 4
scale = "log"
"""

# Factors of several parameters, each a map of the level: a mass error of the
# controller's model (relative to the scenario's values, one of them given) and a ratio
# of its wall-stiffness estimate to the wall's.
MULTI = """
scenario = "fixed-spring-damper"
stop = 1.5
[[factor]]
name = "mass_error"
levels = [-0.5, -0.25, 0.25, 0.5]
[[factor.set]]
parameter = "controller.model.m1"
map = "relative"
[[factor.set]]
parameter = "controller.model.m2"
map = "relative"
base = 0.5
[[factor.set]]
parameter = "controller.model.I2"
map = "relative"
[[factor]]
name = "kenv_ratio"
range = [0.3, 3]
count = 3
scale = "log"
[[factor.set]]
parameter = "controller.kEnv"
map = "times"
base = 1e6
"""


def without_wall_time(path):
    """The table's lines without their last column (wall_seconds, the machine's)."""
    lines = Path(path).read_bytes().split(b"\n")
    assert lines[0].endswith(b",wall_seconds")
    return [line.rsplit(b",", 1)[0] for line in lines if line]


def run_on_one_machine(d, name, text, runs):
    """Writes the sweep file, runs it with `cosim sweep` and gives its table."""
    if not COSIM.is_file():
        pytest.fail(f"{COSIM} is missing: build it with `cargo build --release -p cosim`")
    sweep = d / name
    sweep.write_text(text)
    out = d / "cosim.csv"
    p = subprocess.run([str(COSIM), "sweep", str(sweep), "--out", str(out), "--quiet"],
                       capture_output=True, text=True)
    assert p.returncode == 0, p.stderr
    table = without_wall_time(out)
    assert len(table) == runs + 1, table
    assert all(b",completed,," in row for row in table[1:]), table
    return sweep, table


@pytest.fixture(scope="module")
def single_machine(tmp_path_factory):
    return run_on_one_machine(tmp_path_factory.mktemp("sweep"), "sixteen.toml", SWEEP, 16)


@pytest.fixture(scope="module")
def multi_parameter(tmp_path_factory):
    return run_on_one_machine(tmp_path_factory.mktemp("multi"), "multi.toml", MULTI, 12)


def test_a_local_cluster_gives_the_table_of_cosim_sweep(single_machine, tmp_path):
    sweep, table = single_machine
    out = tmp_path / "dask.csv"
    assert driver.main([str(sweep), "--workers", "2", "--share", "3", "--out", str(out),
                        "--cosim", str(COSIM)]) == 0
    assert without_wall_time(out) == table


def test_factors_of_several_parameters_give_the_table_of_cosim_sweep(multi_parameter, tmp_path):
    sweep, table = multi_parameter
    # The level's column, then each parameter's value (base x (1 + level), base x level).
    assert table[0].startswith(b"run,point,mass_error,controller.model.m1,controller.model.m2,"
                               b"controller.model.I2,kenv_ratio,controller.kEnv,"), table[0]
    assert table[1].startswith(b"0,0,-0.5,0.5,0.25,0.001875,0.3,300000.0,"), table[1]
    out = tmp_path / "dask.csv"
    assert driver.main([str(sweep), "--workers", "2", "--share", "2", "--out", str(out),
                        "--cosim", str(COSIM)]) == 0
    assert without_wall_time(out) == table


def test_an_existing_cluster_is_used_through_its_address(single_machine, tmp_path):
    sweep, table = single_machine
    out = tmp_path / "dask.csv"
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        assert driver.main([str(sweep), "--scheduler", cluster.scheduler_address,
                            "--out", str(out), "--cosim", str(COSIM)]) == 0
    assert without_wall_time(out) == table


def test_a_failing_share_names_the_command_and_cosim_s_message(tmp_path):
    sweep = tmp_path / "bad.toml"
    sweep.write_text(SWEEP.replace("controller.model.m2", "controller.model.m3"))
    with pytest.raises(SystemExit) as e:
        driver.main([str(sweep), "--workers", "1", "--cosim", str(COSIM)])
    assert "no variable 'model.m3'" in str(e.value)
