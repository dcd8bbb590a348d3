"""Where a vertical run's compiled time goes, by numba function (issue 12's profiling, kept).

``perf`` sees numba's machine code only as anonymous JIT addresses. This script compiles the
vertical model's integrators afresh (a private numba cache folder, so that the assembly is at
hand), runs one case under ``perf record`` of its own process, and maps every sampled address
of the JIT code to the function of the integrator's library that holds it (the library's
assembly, assembled with ``as`` for the symbols' sizes; their run-time addresses from numba).
Prints the share of the sampled time per function (inlined code counts to its caller) and,
apart, the shares of the C library (``libm``: transcendental functions called out of line) and
of numba's reference counting (``NRT_incref``/``NRT_decref`` show up as the JIT's hottest two
addresses outside the library when views are counted).

Needs Linux ``perf`` (with permission to sample its own process), and ``as`` and ``nm`` of GNU
binutils. Prints figures, asserts nothing. Run: ``python benchmarks/profile_jit.py [--damper
psrd] [--secondary NAME] [--length 2000] [--solver imex] [--model vertical|full]`` (``full``:
the 3-D model with its own wheel–rail element, ``--law`` its creep law).
"""

import argparse
import bisect
import collections
import os
import shutil
import subprocess
import sys
import tempfile
import time

CACHE = tempfile.mkdtemp(prefix="railregen-profile-")
os.environ["NUMBA_CACHE_DIR"] = CACHE  # before numba is imported: compile, keep the assembly
if "--lines" in sys.argv:
    os.environ["NUMBA_DEBUGINFO"] = "1"  # line tables in the assembly, for --lines

import numpy as np  # noqa: E402

import railregen.vehicle.full_run as full_run  # noqa: E402
import railregen.vehicle.run as run  # noqa: E402
from railregen.config.scenario import scenario_from_dict  # noqa: E402
from railregen.vehicle.vertical import N_POW, output_layout  # noqa: E402

METHODS = {"imex": "imex", "dopri5": "dopri5", "reference": "tr_bdf2"}


def timed_run(sc, sysd):
    if sc.model == "full":
        fs = sc.solver.sample_rate
        t_out = np.arange(int(np.floor(sysd["duration"] * fs)) + 1) / fs
        return full_run.integrate_full(sc, sysd, t_out)
    nd = len(sysd["configs"])
    ny = output_layout(nd, sysd["geometry"].n_track_lumps)["_total"][1]
    last = nd * N_POW + 2 * sysd["geometry"].n_track_lumps
    fs = sc.solver.sample_rate
    t_out = np.arange(int(np.floor(sysd["duration"] * fs)) + 1) / fs
    return run._integrate(sc, sysd, t_out, ny, last, None)


def symbols(asm: str, workdir: str) -> dict[str, tuple[int, int]]:
    """Name -> (offset, size) of every function in the assembled library."""
    src, obj = os.path.join(workdir, "lib.s"), os.path.join(workdir, "lib.o")
    with open(src, "w") as f:
        f.write(asm)
    subprocess.run(["as", "--gdwarf-5", src, "-o", obj], check=True, capture_output=True)
    out = subprocess.run(["nm", "-S", obj], check=True, capture_output=True, text=True).stdout
    syms = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 4 and parts[2] in "TtWw":
            syms[parts[3]] = (int(parts[0], 16), int(parts[1], 16))
    return syms


def _past_end_note(where: str) -> str:
    """A note where ``file:line`` lies past the file's end: a line of a function numba inlined
    into that file's function (seen: the damper kernels' lines under vehicle/vertical.py)."""
    path, _, line = where.rpartition(":")
    if not line.isdigit():
        return ""
    try:
        with open(path) as f:
            n = sum(1 for _ in f)
    except OSError:
        return ""
    return "  (past the file's end: an inlined function's line)" if int(line) > n else ""


def source_lines(obj: str, addresses: list[int]) -> list[str]:
    """``file:line`` of each object-file address (``addr2line`` on the assembled library)."""
    out = subprocess.run(["addr2line", "-e", obj, *[hex(a) for a in addresses]], check=True,
                         capture_output=True, text=True).stdout.split("\n")
    return [line.strip() for line in out[:len(addresses)]]


def short_name(mangled: str) -> str:
    """``railregen.damper.hydraulics._valve_law_inverse`` from numba's mangled name."""
    head = mangled.split("B", 1)[0].removeprefix("_ZN").removeprefix("cfunc._ZN")
    parts, i = [], 0
    while i < len(head) and head[i].isdigit():
        j = i
        while j < len(head) and head[j].isdigit():
            j += 1
        n = int(head[i:j])
        parts.append(head[j:j + n])
        i = j + n
    return ".".join(parts) or mangled[:60]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--damper", default="psrd")
    ap.add_argument("--secondary", default=None)
    ap.add_argument("--length", type=float, default=2000.0)
    ap.add_argument("--solver", default="imex", choices=sorted(METHODS))
    ap.add_argument("--model", default="vertical", choices=("vertical", "full"))
    ap.add_argument("--law", default=None, help="creep law of the 3-D model")
    ap.add_argument("--lines", type=int, default=0,
                    help="also the N hottest source lines (compiled with NUMBA_DEBUGINFO=1, "
                         "which changes the code a little; inlined code counts to its own line "
                         "number, under its caller's file name where numba inlined it)")
    a = ap.parse_args()
    missing = [t for t in ("perf", "as", "nm") if shutil.which(t) is None]
    if missing:
        sys.exit(f"profile_jit: needs {', '.join(missing)} on the PATH")
    case = {"primary_damper": a.damper, "run_in": 50.0, "solver": {"method": a.solver}}
    if a.secondary:
        case["secondary_damper"] = a.secondary
    if a.model == "full":
        case["model"] = "full"
        if a.law:
            case["creep_law"] = a.law
    build = full_run.build_full_system if a.model == "full" else run.build_system
    integrators = full_run.INTEGRATORS if a.model == "full" else run.INTEGRATORS
    sc = scenario_from_dict({**case, "length": 60.0})
    timed_run(sc, build(sc))          # compile (into the private cache)
    sc = scenario_from_dict({**case, "length": a.length})
    sysd = build(sc)
    dispatcher = getattr(integrators, METHODS[a.solver])
    sig = list(dispatcher.overloads)[0]
    library = dispatcher.overloads[sig].library
    work = tempfile.mkdtemp(prefix="railregen-profile-asm-")
    syms = symbols(dispatcher.inspect_asm(sig), work)
    runtime = []
    for name, (_, size) in syms.items():
        try:
            addr = library.get_pointer_to_function(name)
        except Exception:  # local symbols have no run-time entry
            continue
        if addr:
            runtime.append((addr, size, name))
    runtime.sort()
    data = os.path.join(work, "perf.data")
    rec = subprocess.Popen(["perf", "record", "-F", "4000", "-p", str(os.getpid()), "-o",
                            data], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.0)
    start = time.perf_counter()
    res = timed_run(sc, sysd)
    wall = time.perf_counter() - start
    rec.send_signal(2)
    rec.wait()
    script = subprocess.run(["perf", "script", "-i", data, "-F", "ip,dso"],
                            capture_output=True, text=True).stdout
    shutil.rmtree(CACHE, ignore_errors=True)
    starts = [r[0] for r in runtime]
    at_offset = collections.Counter()     # samples per object-file address (for --lines)
    function_at = {}                      # and the function it lies in
    by_function, by_dso = collections.Counter(), collections.Counter()
    jit_other = collections.Counter()
    for line in script.splitlines():
        parts = line.split(None, 1)
        if len(parts) < 2:
            continue
        ip, dso = int(parts[0], 16), parts[1]
        if "perf-" in dso or "JIT" in dso:
            i = bisect.bisect_right(starts, ip) - 1
            if i >= 0 and ip - runtime[i][0] < runtime[i][1]:
                name = short_name(runtime[i][2])
                by_function[name] += 1
                offset = syms[runtime[i][2]][0] + ip - runtime[i][0]
                at_offset[offset] += 1
                function_at[offset] = name
            else:
                jit_other[ip] += 1
        else:
            by_dso[os.path.basename(dso.strip("()"))] += 1
    total = sum(by_function.values()) + sum(jit_other.values()) + sum(by_dso.values())
    print(f"{a.model}, {a.damper}{' + ' + a.secondary if a.secondary else ''}, {a.solver}, "
          f"{a.length:g} m: "
          f"{res.stats[0]} steps, RTF {res.Z.shape[0] / sc.solver.sample_rate / wall:.3g} "
          f"(under perf); {total} samples")
    print("share of samples, compiled functions of the integrator's library:")
    for name, c in by_function.most_common(25):
        print(f"  {100 * c / total:5.1f} %  {name}")
    hottest = 100 * max(jit_other.values(), default=0) / total
    print(f"  {100 * sum(jit_other.values()) / total:5.1f} %  other JIT code (numba's runtime, "
          f"e.g. reference counting; hottest address {hottest:.1f} %)")
    print("outside the JIT code:")
    for name, c in by_dso.most_common(8):
        print(f"  {100 * c / total:5.1f} %  {name}")
    if a.lines:
        offsets = list(at_offset)
        by_line = collections.Counter()
        lines = source_lines(os.path.join(work, "lib.o"), offsets)
        for off, where in zip(offsets, lines, strict=True):
            if function_at[off].startswith("NRT_"):
                # numba's runtime copies carry no line table of their own: addr2line names
                # whatever line precedes them (seen: numba/np/arrayobj.py's np.empty)
                where = f"{function_at[off]} (reference counting)"
            by_line[where.replace(os.getcwd() + os.sep, "")] += at_offset[off]
        print(f"the {a.lines} hottest source lines (NUMBA_DEBUGINFO=1 build; code that numba "
              "inlines itself, inline='always', keeps its line numbers under its caller's file "
              "name, so check the line against the functions inlined there):")
        for where, c in by_line.most_common(a.lines):
            print(f"  {100 * c / total:5.1f} %  {where}{_past_end_note(where)}")
    shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
