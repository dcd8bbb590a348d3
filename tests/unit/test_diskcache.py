"""The disk cache of slow, deterministic arrays (railregen.diskcache) and its use for the
wheel–rail contact tables of the standard profiles."""

import numpy as np
import pytest

from railregen import diskcache
from railregen.diskcache import CACHE_ENV, cached_arrays, entry_path, source_fingerprint


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv(CACHE_ENV, str(tmp_path / "cache"))
    return tmp_path / "cache"


def counting_build(calls, value=1.5):
    def build():
        calls.append(1)
        return {"a": np.arange(4.0) * value, "n": np.asarray((3, 1), np.int64)}
    return build


def test_an_entry_is_built_once_then_read(cache):
    calls = []
    first = cached_arrays("demo", ("x", 0.1), counting_build(calls))
    second = cached_arrays("demo", ("x", 0.1), counting_build(calls))
    assert len(calls) == 1
    assert set(second) == {"a", "n"}
    np.testing.assert_array_equal(second["a"], np.arange(4.0) * 1.5)
    np.testing.assert_array_equal(second["n"], [3, 1])
    assert second["n"].dtype == np.int64
    for name in first:
        assert first[name].tobytes() == second[name].tobytes()
    assert entry_path("demo", ("x", 0.1)).is_file()
    # no temporary file left (railregen.io.atomic_write's .<name>.*.tmp)
    assert [p.suffix for p in cache.rglob("*") if p.is_file()] == [".npz"]


def test_every_key_element_counts_floats_exactly(cache):
    calls = []
    nudged = np.nextafter(0.1, 1.0)
    for key in (("x", 0.1), ("x", nudged), ("y", 0.1), ("x", 0.1, 1)):
        cached_arrays("demo", key, counting_build(calls))
    assert len(calls) == 4
    assert entry_path("demo", ("x", 0.1)) != entry_path("demo", ("x", nudged))
    assert entry_path("demo", ("x", 0.1)) != entry_path("other", ("x", 0.1))


def test_a_damaged_entry_is_rebuilt_and_replaced(cache):
    calls = []
    cached_arrays("demo", ("k",), counting_build(calls))
    path = entry_path("demo", ("k",))
    path.write_bytes(path.read_bytes()[:100])             # truncated, as by a full disk
    again = cached_arrays("demo", ("k",), counting_build(calls))
    assert len(calls) == 2
    np.testing.assert_array_equal(again["a"], np.arange(4.0) * 1.5)
    cached_arrays("demo", ("k",), counting_build(calls))
    assert len(calls) == 2                                 # the rebuilt entry is read


def test_the_cache_off_or_unwritable_still_builds(tmp_path, monkeypatch):
    calls = []
    monkeypatch.setenv(CACHE_ENV, "off")
    assert entry_path("demo", ("k",)) is None
    cached_arrays("demo", ("k",), counting_build(calls))
    cached_arrays("demo", ("k",), counting_build(calls))
    assert len(calls) == 2
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where the cache folder would go")
    monkeypatch.setenv(CACHE_ENV, str(blocker))
    out = cached_arrays("demo", ("k",), counting_build(calls))
    assert len(calls) == 3
    np.testing.assert_array_equal(out["a"], np.arange(4.0) * 1.5)


def test_the_user_cache_folder_is_the_default(monkeypatch):
    import platformdirs

    monkeypatch.delenv(CACHE_ENV, raising=False)
    assert str(diskcache.cache_dir()) == platformdirs.user_cache_dir("railregen",
                                                                     appauthor=False)


def test_the_fingerprint_follows_every_source_file(tmp_path):
    (tmp_path / "sub").mkdir()
    (tmp_path / "a.py").write_text("x = 1\n")
    (tmp_path / "sub" / "b.py").write_text("y = 2\n")
    base = source_fingerprint.__wrapped__(tmp_path)
    (tmp_path / "sub" / "b.py").write_text("y = 3\n")
    edited = source_fingerprint.__wrapped__(tmp_path)
    (tmp_path / "sub" / "b.py").rename(tmp_path / "sub" / "c.py")
    renamed = source_fingerprint.__wrapped__(tmp_path)
    (tmp_path / "notes.txt").write_text("not source")
    assert len({base, edited, renamed}) == 3
    assert source_fingerprint.__wrapped__(tmp_path) == renamed
    assert source_fingerprint() == source_fingerprint.__wrapped__(diskcache.PACKAGE_DIR)


def test_wheel_rail_tables_read_back_equal_a_fresh_build(cache):
    """The standard tables from the disk cache, in a process that has not built them (the
    in-process cache cleared), are bit for bit the tables :func:`_pair_tables` builds."""
    from railregen.contact import geometry as geo
    from railregen.contact.profiles import standard_profile
    from railregen.vehicle import wheel_rail as wr

    args = ("s1002", "60e1", 1 / 40, 1.435, 1.360, 0.43, 2.1e11, 0.28, 0.012, 2e-4)
    wr._standard_tables.cache_clear()
    wr._standard_tables(*args)                             # builds and stores
    assert len(list((cache / "wheel-rail-tables").rglob("*.npz"))) == 1
    wr._standard_tables.cache_clear()
    tab, u, splits, ranges = wr._standard_tables(*args)    # read from disk
    wr._standard_tables.cache_clear()

    pair = geo.prepare_pair(standard_profile("s1002", "wheel"), standard_profile("60e1", "rail"),
                            {"gauge": 1.435, "flange_back": 1.360, "nominal_radius": 0.43,
                             "inclination": 1 / 40})
    ref_tab, ref_u, ref_splits, ref_ranges = wr._pair_tables(pair, 0.012, 2e-4, 2.1e11, 0.28,
                                                             wr.roll_nodes())
    assert tab.shape == ref_tab.shape and not tab.flags.writeable
    assert tab.tobytes() == ref_tab.tobytes() and u.tobytes() == ref_u.tobytes()
    assert splits == tuple(float(s) for s in ref_splits)
    assert ranges == tuple(ref_ranges) and all(type(r) is int for r in ranges)


def test_a_kind_keeps_the_fingerprints_used_last(cache, monkeypatch):
    """Each new fingerprint (an edited or upgraded railregen) starts a folder; a kind keeps
    the KEEP_FINGERPRINTS folders used last, a read counting as a use."""
    import os
    import time

    calls = []
    keep = diskcache.KEEP_FINGERPRINTS
    prints = [f"{i:02d}" * 32 for i in range(keep + 3)]
    for i, fp in enumerate(prints):
        monkeypatch.setattr(diskcache, "source_fingerprint", lambda fp=fp: fp)
        cached_arrays("demo", ("k",), counting_build(calls))
        folder = entry_path("demo", ("k",)).parent
        os.utime(folder, (time.time() - 1000 + 10 * i,) * 2)    # used in this order
        if i == 1:
            oldest_kept = folder
    assert len(calls) == len(prints)
    folders = sorted(d.name for d in (cache / "demo").iterdir())
    assert len(folders) == keep
    assert folders == sorted(fp[:16] for fp in prints[-keep:])
    # a read refreshes a folder: the second-newest read now outlives the rest on the next prune
    monkeypatch.setattr(diskcache, "source_fingerprint", lambda: prints[-keep])
    cached_arrays("demo", ("k",), counting_build(calls))
    assert len(calls) == len(prints)                           # read, not rebuilt
    monkeypatch.setattr(diskcache, "source_fingerprint", lambda: "ff" * 32)
    cached_arrays("demo", ("k",), counting_build(calls))
    names = {d.name for d in (cache / "demo").iterdir()}
    assert len(names) == keep and prints[-keep][:16] in names and "ff" * 8 in names
    assert oldest_kept.name not in names
