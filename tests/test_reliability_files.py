"""Files of a campaign and outputs (issue 30): every entry read or skipped with its reason, stale
data detected by content, the misleading errors of the rig format named for their cause, and a
full disk or the file-size limit named.

In process where that suffices; one workflow test follows a campaign through a replaced file
and a removed run.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import files_config, run_snakemake
from reliability_cases import raw_write, valid_run

from brakefiv.errors import CampaignError, OutputWriteError, RigFormatError
from brakefiv.rig import format as rf

PYTHON = sys.executable


# ---------------------------------------------------------------- every entry read or skipped
def test_every_entry_is_read_or_skipped_with_its_reason(tmp_path: Path) -> None:
    root = tmp_path / "camp"
    rf.write_rig(valid_run(1), root / "run1.nc")
    rf.write_rig(valid_run(3), root / "RUN3.NC")  # a run from a system with upper-case names
    rf.write_rig(valid_run(4), root / ".run4.nc")  # hidden: e.g. a copy in progress
    rf.write_rig(valid_run(5), root / ".sync" / "run5.nc")  # a hidden directory
    (root / "notes.txt").write_text("operator notes\n")
    rf.write_rig(valid_run(6), tmp_path / "elsewhere" / "run6.nc")
    os.symlink(tmp_path / "elsewhere", root / "linked", target_is_directory=True)
    index = rf.check_campaign(root)
    runs = [r["path"] for c in index["conditions"] for r in c["runs"]]
    assert runs == [str(root / "run1.nc"), str(root / "RUN3.NC")]
    skipped = {Path(s["path"]).name: s["reason"] for s in index["files"]["skipped"]}
    assert index["files"]["read"] == 2
    assert set(skipped) == {".run4.nc", ".sync", "notes.txt", "linked"}
    assert skipped[".run4.nc"].startswith("hidden") and skipped[".sync"].startswith("hidden")
    assert skipped["notes.txt"] == rf.SKIP_SUFFIX and skipped["linked"] == rf.SKIP_LINKED_DIR
    # identified by content: the same bytes give the same digest, whatever the name
    assert index["conditions"][0]["runs"][0]["file_sha256"] == rf.file_digest(root / "run1.nc")
    # the parse-time fingerprint lists every entry, read or skipped (stat only)
    listed = {Path(p).name for p, *_ in rf.entry_fingerprints(root)}
    assert listed == {"run1.nc", "RUN3.NC", ".run4.nc", ".sync", "notes.txt", "linked"}


def test_a_campaign_of_skipped_entries_only_says_what_it_skipped(tmp_path: Path) -> None:
    (tmp_path / "notes.txt").write_text("x")
    with pytest.raises(
        CampaignError, match=r"holds no rig runs \(\*\.nc\) \(1 other entries, e\.g\. .*notes\.txt"
    ):
        rf.check_campaign(tmp_path)


# ---------------------------------------------------------------- misleading errors, named
def test_braces_in_a_directory_name_are_named_as_the_directory(tmp_path: Path) -> None:
    root = tmp_path / "camp"
    rf.write_rig(valid_run(1), root / "run1.nc")
    rf.write_rig(valid_run(2), root / "day{2}" / "run2.nc")
    with pytest.raises(RigFormatError) as err:
        rf.check_campaign(root)
    msg = str(err.value)
    assert msg.startswith(str(root / "day{2}" / "run2.nc")) and "its directory 'day{2}'" in msg, msg
    assert "rename the directory" in msg and "file name" not in msg


def test_a_fill_value_equal_to_a_sample_is_named(tmp_path: Path) -> None:
    path = tmp_path / "run1.nc"
    ds = valid_run(1)
    v = ds["acc_normal"].values.copy()
    v[17] = -999.0
    ds["acc_normal"] = ("time", v, ds["acc_normal"].attrs)
    path.parent.mkdir(parents=True, exist_ok=True)
    ds.to_netcdf(path, engine="netcdf4", encoding={"acc_normal": {"_FillValue": -999.0}})
    with pytest.raises(RigFormatError) as err:
        rf.read_rig(path)
    msg = str(err.value)
    assert (
        "variable 'acc_normal' has 1 sample(s) equal to its _FillValue -999.0 (first at sample 17)" in msg
    ), msg
    assert "NaN" not in msg
    # a real NaN is still a NaN
    ds["acc_normal"] = (
        "time",
        np.where(np.arange(v.size) == 3, np.nan, ds["acc_normal"].values),
        {"units": "m s-2"},
    )
    raw_write(ds, tmp_path / "nan.nc")
    with pytest.raises(RigFormatError, match="contains 1 NaN and 0 Inf"):
        rf.read_rig(tmp_path / "nan.nc")


def _without_privileges(code: str) -> subprocess.CompletedProcess[str]:
    """Run Python ``code`` as this user without capabilities (root reads every file)."""
    cmd = [PYTHON, "-c", code]
    if os.geteuid() == 0:
        setpriv = shutil.which("setpriv")
        if setpriv is None:
            pytest.skip("running as root without setpriv: permissions cannot be tested")
        cmd = [setpriv, "--bounding-set=-all", "--inh-caps=-all", *cmd]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120)


def test_permission_denied_is_named_not_a_wrong_format(tmp_path: Path) -> None:
    root = tmp_path / "camp"
    rf.write_rig(valid_run(1), root / "run1.nc")
    rf.write_rig(valid_run(2), root / "run2.nc")
    os.chmod(root / "run2.nc", 0o200)
    code = (
        "from brakefiv.rig.format import check_campaign, read_rig\n"
        "from brakefiv.errors import BrakefivError\n"
        f"for f in (lambda: read_rig({str(root / 'run2.nc')!r}), lambda: check_campaign({str(root)!r})):\n"
        "    try:\n        f()\n    except BrakefivError as e:\n        print(type(e).__name__, e)\n"
    )
    proc = _without_privileges(code)
    lines = proc.stdout.splitlines()
    assert len(lines) == 2, proc.stdout + proc.stderr
    for line in lines:
        assert line.startswith(f"RigFormatError {root / 'run2.nc'}: cannot be read: permission denied"), line
        assert "truncated or wrong format" not in line
    os.chmod(root / "run2.nc", 0o644)


# ---------------------------------------------------------------- full disk, file-size limit
def _write_big(path: Path) -> str:
    return (
        "import numpy as np, xarray as xr\n"
        "from brakefiv.io import write_netcdf\n"
        "from brakefiv.errors import BrakefivError\n"
        "ds = xr.Dataset({'x': ('n', np.random.default_rng(0).standard_normal(200000))})\n"
        "try:\n"
        f"    write_netcdf(ds, {str(path)!r})\n"
        "except BrakefivError as e:\n"
        "    print(type(e).__name__, e)\n"
    )


def test_the_file_size_limit_is_a_named_error(tmp_path: Path) -> None:
    import resource

    out = tmp_path / "big.nc"

    def limit() -> None:
        resource.setrlimit(resource.RLIMIT_FSIZE, (256 * 1024, 256 * 1024))

    proc = subprocess.run(
        [PYTHON, "-c", _write_big(out)], capture_output=True, text=True, timeout=120, preexec_fn=limit
    )
    assert proc.stdout.startswith(
        f"OutputWriteError {out}: cannot be written: it reached the file-size limit"
    ), proc.stdout + proc.stderr[-2000:]
    assert "262144 bytes" in proc.stdout
    assert not out.exists() and not [p for p in tmp_path.iterdir() if ".tmp" in p.name]


def test_a_full_file_system_is_a_named_error(tmp_path: Path) -> None:
    """A 128 kB tmpfs in a private mount namespace (unshare), written with a 1.6 MB file."""
    unshare = shutil.which("unshare")
    mnt = tmp_path / "small"
    mnt.mkdir()
    out = mnt / "results" / "big.nc"
    script = tmp_path / "write.py"
    script.write_text(_write_big(out))
    cmd = f"mount -t tmpfs -o size=128k none {mnt} && exec {PYTHON} {script}"
    proc = subprocess.run(
        [unshare or "unshare", "-rm", "sh", "-c", cmd], capture_output=True, text=True, timeout=120
    )
    if unshare is None or "mount" in proc.stderr and "OutputWriteError" not in proc.stdout:
        pytest.skip(f"no private tmpfs here (unshare -rm): {proc.stderr[-300:]}")
    assert proc.stdout.startswith(
        f"OutputWriteError {out}: cannot be written: no space left on the file system"
    ), proc.stdout + proc.stderr[-2000:]


def test_write_errors_are_named_only_for_space_and_size(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from brakefiv import io

    target = tmp_path / "out" / "result.nc"

    def hdf_failure() -> None:
        with io.atomic_path(target) as tmp:
            tmp.write_bytes(b"x" * 1000)
            raise RuntimeError("NetCDF: HDF error")

    # plenty of space, no limit: the library's error stays what it is
    with pytest.raises(RuntimeError, match="HDF error"):
        hdf_failure()
    # no space left: the same failure is named
    monkeypatch.setattr(os, "statvfs", lambda p: os.statvfs_result((4096, 4096, 100, 0, 0, 10, 0, 0, 0, 255)))
    with pytest.raises(
        OutputWriteError, match=r"no space left on the file system holding .* \(0 bytes free, 1000"
    ):
        hdf_failure()
    assert not target.exists() and not list(target.parent.glob(".*.tmp*"))


# ---------------------------------------------------------------- stale data (workflow)
@pytest.mark.workflow
def test_a_replaced_or_removed_run_is_seen_by_its_content(tmp_path: Path) -> None:
    """A run replaced by a file with an older modification time reruns its condition (the
    content digest changed); a run removed with its condition takes the condition's outputs
    with it; a build where nothing changed does nothing."""
    data = tmp_path / "data"
    for r in (1, 2, 3):
        rf.write_rig(valid_run(r), data / f"run{r}.nc")
    fast = valid_run(1)
    fast["speed"] = ("time", np.full(fast.sizes["time"], 50.0), {"units": "km/h"})
    fast.attrs["nominal_speed"] = 50.0
    rf.write_rig(fast, data / "only50.nc")
    cfg = files_config(tmp_path, data)
    wd = tmp_path / "wd"
    cond30 = wd / "results/lab/preprocessed/T20/drag_v30.nc"
    cond50 = wd / "results/lab/preprocessed/T20/drag_v50.nc"
    targets = ("results/lab/rig/index.json", "results/lab/preprocessed/T20/drag_v30.nc")
    run_snakemake(wd, "--", *targets, "results/lab/preprocessed/T20/drag_v50.nc", config=cfg, cores=1)
    before = cond30.read_bytes()
    assert cond50.exists()
    # run2 replaced by other content with a modification time in the year 2000; run only50 removed
    new = valid_run(22)
    new.attrs["run"] = np.int32(2)
    rf.write_rig(new, tmp_path / "new2.nc")
    os.utime(tmp_path / "new2.nc", (946684800, 946684800))
    os.replace(tmp_path / "new2.nc", data / "run2.nc")
    (data / "only50.nc").unlink()
    proc = run_snakemake(wd, "--", *targets, config=cfg, cores=1)
    log = (wd / "results/lab/logs/rig_index/index.log").read_text()
    assert cond30.read_bytes() != before, "the condition of the replaced run was not rebuilt"
    assert not cond50.exists() and not (wd / "results/lab/preprocessed/runs/T20/drag_v50").exists()
    assert (
        "removed results/lab/preprocessed/T20/drag_v50.nc: its condition is no longer in the campaign" in log
    )
    index = json.loads((wd / targets[0]).read_text())
    assert [r["file_sha256"] for r in index["conditions"][0]["runs"]][1] == rf.file_digest(data / "run2.nc")
    assert "condition_lab_drag" in proc.stdout + proc.stderr
    again = run_snakemake(wd, "-n", "--", *targets, config=cfg, cores=1)
    assert "Nothing to be done" in again.stdout + again.stderr, (again.stdout + again.stderr)[-2000:]
