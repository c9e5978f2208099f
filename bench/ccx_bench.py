#!/usr/bin/python3
"""halewing against CalculiX (ccx) on identical meshes: lowest 10 modes, wall time, peak memory.

Usage (Debian's /usr/bin/python3, standard library only):
  bench/ccx_bench.py [--bin build-perf/bin/halewing] [--cases shell,solid,wing] [--sizes S,M,L]
                     [--repeat 3] [--threads 2] [--work /tmp/halewing-bench]

Each case/size: mesh with the gmsh CLI (or the wing's MODEL.toml), `halewing convert` to a deck,
then `halewing modes` and `ccx` run alternately `repeat` times in this one invocation, under
/usr/bin/time -v with OMP_NUM_THREADS=threads for both. Medians are reported. Both write mode
shapes (halewing VTK, ccx .frd), so output cost is on both sides.

Wing case (--cases wing --wing S=bench/wing/wing_S.toml ...): the [wing] MODEL.toml is meshed once
with `halewing mesh` to wing.msh (kept and reused while newer than the TOML), and a second MODEL.toml
(wing_msh.toml) reads that .msh through [mesh] file with the same materials, sections, root fix and
tip store. The CalculiX deck is converted from wing_msh.toml, so ccx and the "halewing" column solve
the identical mesh; "halewing+mesh" is `halewing modes` on the [wing] TOML itself (Gmsh meshing
included, which ccx does not do), run --wing-full-repeat times.
"""
import argparse
import json
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# name -> (geo, dimension, {size: gmsh numbers})
CASES = {
    "shell": ("strip_shell.geo", 2, {
        "S": {"nx": 120, "ny": 4},     # ~10k DOFs
        "M": {"nx": 300, "ny": 12},    # ~69k
        "L": {"nx": 640, "ny": 26},    # ~307k
    }),
    "solid": ("strip_solid.geo", 3, {
        "S": {"nx": 100, "ny": 4, "nz": 1},   # ~10k DOFs
        "M": {"nx": 300, "ny": 8, "nz": 2},   # ~87k
        "L": {"nx": 600, "ny": 12, "nz": 3},  # ~344k
        "I": {"nx": 600, "ny": 14, "nz": 2},  # 291,600: the strip of issue #20
    }),
}

SHELL_TOML = """name = "{name}"
[mesh]
file = "{msh}"
[[material]]
name = "steel"
E = 200e9
nu = 0.3
rho = 7850.0
[[section]]
group = "strip"
kind = "{kind}"
material = "steel"
{thickness}
[[fix]]
group = "root"
dofs = "all"
[solver]
modes = 10
profile = true
"""


def toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (int, float)):
        return repr(v)
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise ValueError(f"cannot write {v!r} as TOML")


def toml_dump(tables):
    """A TOML text for a dict of top-level scalars and one level of tables (what a wing model has)."""
    out = [f"{k} = {toml_value(v)}" for k, v in tables.items() if not isinstance(v, dict)]
    for k, v in tables.items():
        if isinstance(v, dict):
            out.append(f"\n[{k}]")
            out += [f"{kk} = {toml_value(vv)}" for kk, vv in v.items()]
    return "\n".join(out) + "\n"


def deck_sections(inp):
    """Materials and sections of a halewing-written CalculiX deck: [(group, kind, material dict, thickness)]."""
    lines = open(inp).read().splitlines()
    mats, secs = {}, []
    i = 0
    while i < len(lines):
        up = lines[i].upper()
        if up.startswith("*MATERIAL,"):
            name = re.search(r"NAME=(\S+)", lines[i], re.I).group(1)
            mats[name] = m = {}
            i += 1
            while i < len(lines) and not lines[i].upper().startswith(("*SOLID SECTION", "*SHELL SECTION", "*MATERIAL")):
                key = lines[i].upper()
                if key.startswith("*ELASTIC"):
                    if "ENGINEERING" in key:
                        vals = [float(x) for x in (lines[i + 1] + "," + lines[i + 2]).split(",") if x.strip()]
                        for k, v in zip(("E_x", "E_y", "E_z", "nu_xy", "nu_xz", "nu_yz", "G_xy", "G_xz", "G_yz"), vals):
                            m[k] = v
                        i += 2
                    elif "TYPE" in key:
                        sys.exit(f"{inp}: unsupported {lines[i]}")
                    else:
                        e, nu = [float(x) for x in lines[i + 1].split(",")[:2]]
                        m["E"], m["nu"] = e, nu
                        i += 1
                elif key.startswith("*DENSITY"):
                    m["rho"] = float(lines[i + 1].split(",")[0])
                    i += 1
                i += 1
            continue
        if up.startswith(("*SOLID SECTION", "*SHELL SECTION")):
            elset = re.search(r"ELSET=SEC\d+_(\S+?)(,|$)", lines[i], re.I).group(1).lower()
            mat = re.search(r"MATERIAL=(\S+?)(,|$)", lines[i], re.I).group(1)
            thick = float(lines[i + 1].split(",")[0]) if up.startswith("*SHELL") else 0.0
            secs.append((elset, "shell" if up.startswith("*SHELL") else "solid", mat, thick))
        if up.startswith("*TIE"):
            sys.exit(f"{inp}: the wing has ties; the identical-mesh path supports tie-free wings (bond = perfect)")
        i += 1
    return [(g, k, mats[m], t) for g, k, m, t in secs]


def filter_msh(src, dst, keep):
    """Copy an MSH 4.1 ASCII file keeping only the physical groups named in keep (and their elements).

    `halewing mesh` writes every group of the wing, including the balsa-spar interface face groups,
    whose faces coincide (balsa_spar and balsa_spar_wide hold the same faces as separate elements);
    the [mesh] reader rejects such duplicate elements, and the identical-mesh model needs none of them.
    """
    lines = open(src).read().split("\n")
    out, i = [], 0
    tags = {}  # physical tag -> name, for the kept groups
    kept_entities = set()
    while i < len(lines):
        ln = lines[i]
        if ln == "$PhysicalNames":
            n = int(lines[i + 1])
            rows = lines[i + 2:i + 2 + n]
            keep_rows = [r for r in rows if r.split(" ", 2)[2].strip('"') in keep]
            for r in keep_rows:
                dim, tag, _ = r.split(" ", 2)
                tags[(int(dim), int(tag))] = True
            out += [ln, str(len(keep_rows))] + keep_rows
            i += 2 + n
            continue
        if ln == "$Entities":
            counts = [int(x) for x in lines[i + 1].split()]
            out += [ln, lines[i + 1]]
            i += 2
            for dim, cnt in enumerate(counts):
                for _ in range(cnt):
                    t = lines[i].split()
                    nbox = 4 if dim == 0 else 7
                    nphys = int(t[nbox])
                    phys = [int(x) for x in t[nbox + 1:nbox + 1 + nphys]]
                    kp = [x for x in phys if (dim, x) in tags]
                    if kp:
                        kept_entities.add((dim, int(t[0])))
                    rest = t[nbox + 1 + nphys:]
                    out.append(" ".join(t[:nbox] + [str(len(kp))] + [str(x) for x in kp] + rest) + " ")
                    i += 1
            continue
        if ln == "$Elements":
            nb, ne, mn, mx = [int(x) for x in lines[i + 1].split()]
            blocks, j, total = [], i + 2, 0
            for _ in range(nb):
                dim, tag, typ, n = [int(x) for x in lines[j].split()]
                if (dim, tag) in kept_entities:
                    blocks.append(lines[j:j + 1 + n])
                    total += n
                j += 1 + n
            ids = [int(b.split()[0]) for blk in blocks for b in blk[1:]]
            out += [ln, f"{len(blocks)} {total} {min(ids)} {max(ids)}"] + [x for blk in blocks for x in blk]
            i = j
            continue
        out.append(ln)
        i += 1
    open(dst, "w").write("\n".join(out))


def wing_msh_model(args, toml, d):
    """wing.msh and wing_msh.toml for a [wing] model (see the module docstring); returns (path, meshing s)."""
    import tomllib
    src = tomllib.load(open(toml, "rb"))
    if src.get("mass_correction", {}).get("total_mass", 0.0) != 0.0:
        sys.exit(f"{toml}: mass correction scales densities per mesh; the identical-mesh path does not copy it")
    full = os.path.join(d, "wing_full.msh")
    mesh_s = None
    if not os.path.exists(full) or os.path.getmtime(full) < os.path.getmtime(toml):
        t0 = time.time()
        subprocess.run([args.bin, "mesh", toml, "--out", full], check=True, stdout=subprocess.DEVNULL)
        mesh_s = time.time() - t0
    comps = src.get("wing", {}).get("components", ["spar", "ribs", "balsa", "store"])
    keep = {"root", "tip", "spar", "ribs", "balsa", "balsa_root"}
    filter_msh(full, os.path.join(d, "wing.msh"), keep)
    # Materials and sections as the wing builder makes them: from the deck of a coarse copy of the
    # model (materials do not depend on the mesh; mass correction is refused above).
    coarse = dict(src)
    coarse["name"] = src.get("name", "wing") + "-materials"
    coarse["mesh_controls"] = dict(src.get("mesh_controls", {}), span_size=0.02, section_size=0.006,
                                   width_elements=2, thickness_elements=2)
    ctoml = os.path.join(d, "materials.toml")
    open(ctoml, "w").write(toml_dump(coarse))
    cinp = os.path.join(d, "materials.inp")
    subprocess.run([args.bin, "convert", ctoml, "--to", "calculix", "--modes", "10", "--out", cinp], check=True,
                   stdout=subprocess.DEVNULL)
    out = [f'name = {json.dumps(src.get("name", "wing") + "-msh")}', "", "[mesh]", 'file = "wing.msh"']
    if "balsa" in comps and "ribs" in comps and src.get("balsa", {}).get("rib_bond", "none") != "perfect":
        # Unbonded balsa-rib faces: the balsa's nodes there are copies of the rib's, meant to stay apart.
        out.append('coincident_nodes = "separate"')
    for k, (group, kind, mat, thick) in enumerate(deck_sections(cinp)):
        out += ["", "[[material]]", f'name = "m{k}_{group}"'] + [f"{a} = {b!r}" for a, b in mat.items()]
        out += ["", "[[section]]", f'group = "{group}"', f'kind = "{kind}"', f'material = "m{k}_{group}"']
        if kind == "shell":
            out.append(f"thickness = {thick!r}")
    out += ["", "[[fix]]", 'group = "root"', 'dofs = "all"']
    if "balsa" in comps and src.get("balsa", {}).get("clamp_at_root", False):
        out += ["", "[[fix]]", 'group = "balsa_root"', 'dofs = "all"']
    if "store" in comps:  # as meshes/wing_builder.cpp: M at (L, 0, 0), Ixx = Izz = I_phi, Iyy = I_chordwise
        st = src.get("store", {})
        span = src.get("wing", {}).get("span", 0.4508)
        it = st.get("inertia_torsion", 0.9753e-4)
        out += ["", "[[point_mass]]", f"position = [{span!r}, 0.0, 0.0]", f"mass = {st.get('mass', 0.0417)!r}",
                f"inertia = [{it!r}, {st.get('inertia_chordwise', 0.0)!r}, {it!r}]", 'attach = "tip"']
    out += ["", "[solver]", "modes = 10", "profile = true", ""]
    path = os.path.join(d, "wing_msh.toml")
    open(path, "w").write("\n".join(out))
    return path, mesh_s


def timed(cmd, cwd, threads, log):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    full = ["/usr/bin/time", "-v"] + cmd
    with open(log, "w") as f:
        p = subprocess.run(full, cwd=cwd, env=env, stdout=f, stderr=subprocess.STDOUT)
    text = open(log).read()
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}; see {log}")
    m = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", text)
    parts = [float(x) for x in m.group(1).split(":")]
    wall = sum(v * 60 ** (len(parts) - 1 - i) for i, v in enumerate(parts))
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", text).group(1)) / 1024.0
    return wall, rss, text


def ccx_frequencies(dat):
    f, table = [], False
    for line in open(dat):
        if "E I G E N V A L U E   O U T P U T" in line:
            table = True
            continue
        if not table:
            continue
        tok = line.split()
        if len(tok) == 5 and tok[0].isdigit():
            f.append(float(tok[3]))
        elif f:
            break
    return f


def dofs_of(modes_json):
    return json.load(open(modes_json))["mesh"]["dofs"]


def run_case(args, case, size, work):
    name = f"{case}_{size}"
    d = os.path.join(work, name)
    os.makedirs(d, exist_ok=True)
    full_toml = mesh_s = None
    if case == "wing":
        full_toml = os.path.abspath(args.wing_toml[size])
        toml, mesh_s = wing_msh_model(args, full_toml, d)
    else:
        geo, dim, sizes = CASES[case]
        msh = os.path.join(d, name + ".msh")
        if not os.path.exists(msh):
            if shutil.which("gmsh"):
                cmd = ["gmsh", os.path.join(HERE, geo), f"-{dim}", "-order", "2", "-format", "msh41", "-o", msh]
            else:  # only the Gmsh SDK: bench/geo2msh.cpp, built once into the work directory
                tool = os.path.join(work, "geo2msh")
                if not os.path.exists(tool):
                    subprocess.run(["g++", "-O1", "-o", tool, os.path.join(HERE, "geo2msh.cpp"), "-lgmsh"], check=True)
                cmd = [tool, os.path.join(HERE, geo), str(dim), "2", msh]
            for k, v in sizes[size].items():
                cmd += ["-setnumber", k, str(v)]
            subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        toml = os.path.join(d, name + ".toml")
        with open(toml, "w") as f:
            f.write(SHELL_TOML.format(name=name, msh=name + ".msh", kind="shell" if case == "shell" else "solid",
                                      thickness="thickness = 0.00127" if case == "shell" else ""))
    inp = os.path.join(d, "job.inp")
    subprocess.run([args.bin, "convert", toml, "--to", "calculix", "--modes", "10", "--out", inp], check=True,
                   stdout=subprocess.DEVNULL)
    hw, hm, cw, cm, stages, fw, fm, fstages, loads = [], [], [], [], [], [], [], [], []
    bw, bm, bstages, fb = [], [], [], None
    fh = fc = ff = None

    def halewing_run(model, out, binary=None):
        w, m, _ = timed([binary or args.bin, "modes", model, "--modes", "10", "--out", os.path.join(d, out)], d,
                        args.threads, os.path.join(d, out + ".log"))
        j = json.load(open(os.path.join(d, out, "modes.json")))
        st = dict(j.get("timing_s", {}))
        st["rest"] = w - sum(st.values())  # process start, model read checks, labels, VTK output
        return w, m, [x["frequency_hz"] for x in j["modes"]], st

    full_repeat = args.repeat if args.wing_full_repeat is None else args.wing_full_repeat
    for r in range(args.repeat):
        loads.append(os.getloadavg()[0])
        w, m, fh, st = halewing_run(toml, "hw")
        hw.append(w)
        hm.append(m)
        stages.append(st)
        loads.append(os.getloadavg()[0])
        w, m, _ = timed(["ccx", "-i", "job"], d, args.threads, os.path.join(d, "ccx.log"))
        cw.append(w)
        cm.append(m)
        fc = ccx_frequencies(os.path.join(d, "job.dat"))
        if args.bin_before:  # the previous build in the same loop: before/after under the same load
            loads.append(os.getloadavg()[0])
            w, m, fb, st = halewing_run(toml, "hw_before", args.bin_before)
            bw.append(w)
            bm.append(m)
            bstages.append(st)
        if full_toml and r < full_repeat:
            loads.append(os.getloadavg()[0])
            w, m, ff, st = halewing_run(full_toml, "hw_full")
            fw.append(w)
            fm.append(m)
            fstages.append(st)
    loads.append(os.getloadavg()[0])
    n = min(len(fh), len(fc), 10)
    diff = max(abs(fh[k] - fc[k]) / fc[k] for k in range(n)) * 100
    med = lambda v: statistics.median(v)
    stage = {k: med([s.get(k, 0.0) for s in stages]) for k in stages[0]}
    row = dict(case=case, size=size, dofs=dofs_of(os.path.join(d, "hw", "modes.json")),
               halewing_s=med(hw), ccx_s=med(cw), ratio=med(hw) / med(cw), halewing_mb=med(hm), ccx_mb=med(cm),
               max_diff_pct=diff, f_halewing=fh[:n], f_ccx=fc[:n], halewing_runs=hw, ccx_runs=cw, stages=stage,
               halewing_mb_runs=hm, ccx_mb_runs=cm, load_1min=loads, runs=len(hw))
    if bw:
        row.update(before_s=med(bw), before_mb=med(bm), ratio_before=med(bw) / med(cw), before_runs=bw,
                   before_mb_runs=bm, before_stages={k: med([s.get(k, 0.0) for s in bstages]) for k in bstages[0]},
                   f_before=fb[:n], max_rel_diff_vs_before=max(abs(fh[k] - fb[k]) / fb[k] for k in range(n)))
    if fw:
        row.update(halewing_full_s=med(fw), halewing_full_mb=med(fm), ratio_full=med(fw) / med(cw),
                   halewing_full_runs=fw, full_stages={k: med([s.get(k, 0.0) for s in fstages]) for k in fstages[0]},
                   full_vs_msh_max_diff_pct=max(abs(ff[k] - fh[k]) / fh[k] for k in range(n)) * 100,
                   max_diff_full_pct=max(abs(ff[k] - fc[k]) / fc[k] for k in range(n)) * 100,
                   f_halewing_full=ff[:n], mesh_command_s=mesh_s)
    print(f"{case:6s} {size}  {row['dofs']:8d} DOFs  halewing {row['halewing_s']:7.2f} s {row['halewing_mb']:7.0f} MB"
          f"   ccx {row['ccx_s']:7.2f} s {row['ccx_mb']:7.0f} MB   ratio {row['ratio']:.2f}   max df {diff:.3f} %"
          f"   load {min(loads):.1f}-{max(loads):.1f}", flush=True)
    if bw:
        print(f"{'':9s} before {row['before_s']:7.2f} s {row['before_mb']:7.0f} MB   ratio {row['ratio_before']:.2f}"
              f"   max rel df new vs before {row['max_rel_diff_vs_before']:.2e}", flush=True)
        print(f"{'':9s} before stages (median s): " + ", ".join(f"{k} {v:.2f}" for k, v in row["before_stages"].items()),
              flush=True)
    if fw:
        print(f"{'':9s} halewing+mesh {row['halewing_full_s']:7.2f} s {row['halewing_full_mb']:7.0f} MB"
              f"   ratio {row['ratio_full']:.2f}   [wing] vs .msh max df {row['full_vs_msh_max_diff_pct']:.2e} %",
              flush=True)
    print(f"{'':9s} stages (median s): " + ", ".join(f"{k} {v:.2f}" for k, v in stage.items()), flush=True)
    if args.json:  # rows so far, so that a long run that is stopped keeps its finished sizes
        args.rows_so_far.append(row)
        json.dump(args.rows_so_far, open(args.json, "w"), indent=1)
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(ROOT, "build-perf", "bin", "halewing"))
    ap.add_argument("--cases", default="shell,solid")
    ap.add_argument("--sizes", default="S,M,L")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--bin-before", default=None,
                    help="a second halewing (the build before a change), run in the same loop as --bin")
    ap.add_argument("--work", default="/tmp/halewing-bench")
    ap.add_argument("--wing", action="append", default=[], help="SIZE=MODEL.toml for the wing case")
    ap.add_argument("--wing-full-repeat", type=int, default=None,
                    help="runs of halewing on the [wing] TOML itself (meshing included); default --repeat")
    ap.add_argument("--json", default=None, help="write the rows here (after each size)")
    args = ap.parse_args()
    args.bin, args.work = os.path.abspath(args.bin), os.path.abspath(args.work)
    if args.bin_before:
        args.bin_before = os.path.abspath(args.bin_before)
    args.wing_toml = dict(w.split("=", 1) for w in args.wing)
    args.rows_so_far = []
    os.makedirs(args.work, exist_ok=True)
    rows = []
    for case in args.cases.split(","):
        for size in args.sizes.split(","):
            if case == "wing" and size not in args.wing_toml:
                continue
            rows.append(run_case(args, case, size, args.work))
    print()
    print("| case | DOFs | halewing s | ccx s | ratio | halewing MB | ccx MB | max freq diff % | runs |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for r in rows:
        print(f"| {r['case']} {r['size']} | {r['dofs']} | {r['halewing_s']:.2f} | {r['ccx_s']:.2f} | {r['ratio']:.2f} |"
              f" {r['halewing_mb']:.0f} | {r['ccx_mb']:.0f} | {r['max_diff_pct']:.3f} | {r['runs']} |")
        if "halewing_full_s" in r:
            print(f"| {r['case']} {r['size']} halewing+mesh | {r['dofs']} | {r['halewing_full_s']:.2f} | {r['ccx_s']:.2f} |"
                  f" {r['ratio_full']:.2f} | {r['halewing_full_mb']:.0f} | {r['ccx_mb']:.0f} |"
                  f" {r['max_diff_full_pct']:.3f} | {len(r['halewing_full_runs'])} |")
    # Growth of halewing's wall time with DOFs per case: least-squares slope of log t on log n.
    for case in sorted(set(r["case"] for r in rows)):
        rr = [r for r in rows if r["case"] == case]
        if len(rr) < 2:
            continue
        for key in ("halewing_s", "halewing_full_s", "ccx_s"):
            if not all(key in r for r in rr):
                continue
            x = [math.log(r["dofs"]) for r in rr]
            y = [math.log(r[key]) for r in rr]
            mx, my = sum(x) / len(x), sum(y) / len(y)
            slope = sum((a - mx) * (b - my) for a, b in zip(x, y)) / sum((a - mx) ** 2 for a in x)
            print(f"{case}: {key} ~ DOFs^{slope:.2f}")
    if args.json:
        json.dump(rows, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
