#!/usr/bin/env python3
"""The adversarial pass over every sloshsph subcommand, against the rules of
docs/reliability.md ("Rules every command obeys"): hand-edited run, comparison, study and sweep directories (rows reordered, values
and JSON fields replaced, files truncated, replaced by FIFOs, directories, links to files
outside or dangling links), mutated case and sweep files, random --set values and arguments.

Each trial copies a fresh set of directories (made once by the binary under test), applies its
mutations and runs one command under a 60 s limit. A trial is a finding when the command exits
with a code outside 0 1 2 3 4 5 130 (101 is a panic), prints a panic, runs out of time, changes
anything outside its output area or an input it reads, loses or changes a file of the user's
(one is planted in every directory), writes anything when it refuses (exit 2: only a lock file
may appear and planted temporary links go), or prints more than 20 000 bytes. Not part of
`cargo test` (it takes minutes). Usage:
    cargo build --release && nice -n 10 scripts/adversarial.py BINARY TRIALS SEED WORK_DIR
Prints the exit codes per scenario and every finding; each finding's directory is kept in
WORK_DIR/bug-N.
"""
import hashlib, json, os, random, shutil, signal, stat, subprocess, sys, time

BIN, N, SEED, BASE = os.path.abspath(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3]), os.path.abspath(sys.argv[4])
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASE = f"{REPO}/cases/ono2007-sloshing.toml"
WORK = f"{BASE}/work-{SEED}"
TEMPL = f"{BASE}/templates"
os.makedirs(f"{BASE}/xdg", exist_ok=True)
ENV = dict(os.environ, XDG_RUNTIME_DIR=f"{BASE}/xdg", VK_ICD_FILENAMES="/nonexistent.json")
OK_CODES = {0, 1, 2, 3, 4, 5, 130}
TINY = ["--set", "particles.spacing=0.05", "--set", "time.settling=0.05"]
rng = random.Random(SEED)


def sh(args, cwd, timeout=60):
    t0 = time.time()
    try:
        p = subprocess.run([BIN] + args, cwd=cwd, env=ENV, stdin=subprocess.DEVNULL,
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=timeout)
        return p.returncode, (p.stdout + p.stderr).decode("utf-8", "replace"), time.time() - t0
    except subprocess.TimeoutExpired as e:
        return "timeout", ((e.stdout or b"") + (e.stderr or b"")).decode("utf-8", "replace"), time.time() - t0


def make_templates():
    if os.path.isdir(TEMPL):
        return
    os.makedirs(TEMPL)
    t = TEMPL
    shutil.copy(CASE, f"{t}/case.toml")
    base = ["run", "case.toml", "--backend", "cpu", "--quiet"] + TINY
    for name, end, extra in [("done", "0.3", ["--set", "output.snapshot_interval=0.1"]),
                             ("done2", "0.3", ["--set", "excitation.omega=4.0"]),
                             ("blow", "1", ["--set", "time.dt=5e-3"])]:
        rc, out, _ = sh(base + ["--out", name, "--set", f"time.end={end}"] + extra, t)
        assert rc in (0, 1), out
    # A 3-D box and a dam break, whose reports read other files.
    for name, case, extra in [("box", "paper-tank-3d.toml", ["--set", "particles.spacing=0.1"]),
                              ("dam", "dam-break.toml", ["--set", "particles.spacing=0.02"])]:
        rc, out, _ = sh(["run", f"{REPO}/cases/{case}", "--out", name, "--backend", "cpu", "--quiet", "--set",
                         "time.end=0.3", "--set", "time.settling=0.1", "--set", "output.snapshot_interval=0.1"]
                        + extra, t)
        assert rc == 0, out
    # An interrupted run with a checkpoint.
    p = subprocess.Popen([BIN] + base + ["--out", "int", "--set", "time.end=1.5"], cwd=t, env=ENV,
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    while not os.path.exists(f"{t}/int/timeseries.csv") or open(f"{t}/int/timeseries.csv").read().count("\n") < 20:
        time.sleep(0.01)
    p.send_signal(signal.SIGTERM)
    assert p.wait() == 130
    rc, out, _ = sh(["compare", "done", "done2", "--out", "cmp"], t)
    assert rc == 0, out
    rc, out, _ = sh(["study", "spacing", "case.toml", "--factors", "1", "--out", "st", "--backend", "cpu", "--quiet",
                     "--set", "time.end=0.1"] + TINY, t)
    assert rc == 0, out
    with open(f"{t}/s.toml", "w") as f:
        f.write('name = "s"\ncase = "case.toml"\nset = ["time.end=0.1", "particles.spacing=0.05", '
                '"time.settling=0.05"]\n[[axis]]\nkey = "excitation.omega"\nvalues = [3.0, 4.0]\n')
    rc, out, _ = sh(["sweep", "s.toml", "--out", "sw", "--jobs", "1", "--backend", "cpu"], t)
    assert rc == 0, out
    rc, out, _ = sh(["sweep", "s.toml", "--out", "swp", "--prepare-only"], t)
    assert rc == 0, out


# ---------------------------------------------------------------- snapshots of a tree

def tree(root):
    """path -> (kind, digest) of every entry below root, links not followed."""
    out = {}
    for d, dirs, files in os.walk(root, followlinks=False):
        for n in dirs + files:
            p = os.path.join(d, n)
            st = os.lstat(p)
            rel = os.path.relpath(p, root)
            if stat.S_ISLNK(st.st_mode):
                out[rel] = ("link", os.readlink(p))
            elif stat.S_ISDIR(st.st_mode):
                out[rel] = ("dir", "")
            elif stat.S_ISREG(st.st_mode):
                with open(p, "rb") as f:
                    out[rel] = ("file", hashlib.sha1(f.read()).hexdigest())
            else:
                out[rel] = ("other", "")
    return out


def inside(rel, areas):
    return any(rel == a or rel.startswith(a.rstrip("/") + "/") for a in areas)


# ---------------------------------------------------------------- mutations

WEIRD_NUMS = ["-1", "0", "1e300", "-1e300", "1e-300", "nan", "inf", "-inf", "18446744073709551615",
              "9223372036854775807", "-9223372036854775808", "0.5", "1e30", "3", "-0", "1e-45", "\"x\"", "true",
              "[]", "{}", "null", "2.5e-3", "1e9", "4294967296"]


def weird_json_value():
    v = rng.choice(WEIRD_NUMS)
    try:
        return json.loads(v)
    except Exception:
        return v


def mutate_json_obj(obj, depth=0):
    """Changes one random leaf (or drops a key) of a JSON value."""
    if isinstance(obj, dict) and obj:
        k = rng.choice(list(obj))
        r = rng.random()
        if r < 0.1:
            del obj[k]
        elif r < 0.5 and isinstance(obj[k], (dict, list)) and depth < 6:
            mutate_json_obj(obj[k], depth + 1)
        else:
            obj[k] = weird_json_value()
    elif isinstance(obj, list) and obj:
        i = rng.randrange(len(obj))
        r = rng.random()
        if r < 0.1:
            del obj[i]
        elif r < 0.2:
            obj.append(obj[i])
        elif r < 0.3:
            rng.shuffle(obj)
        elif isinstance(obj[i], (dict, list)) and depth < 6:
            mutate_json_obj(obj[i], depth + 1)
        else:
            obj[i] = weird_json_value()


def mutate_json_file(p):
    if not os.path.lexists(p) or not stat.S_ISREG(os.lstat(p).st_mode):
        return
    try:
        obj = json.load(open(p))
    except Exception:
        return mutate_bytes(p)
    for _ in range(rng.randint(1, 3)):
        mutate_json_obj(obj)
    with open(p, "w") as f:
        json.dump(obj, f)


def mutate_csv_file(p):
    if not stat.S_ISREG(os.lstat(p).st_mode):
        return
    try:
        lines = open(p, encoding="utf-8", errors="replace").read().split("\n")
    except Exception:
        return
    if lines and lines[-1] == "":
        lines.pop()
    if not lines:
        return
    r = rng.random()
    n = len(lines)
    if r < 0.15 and n > 3:
        i, j = rng.randrange(1, n), rng.randrange(1, n)
        lines[i], lines[j] = lines[j], lines[i]
    elif r < 0.25 and n > 2:
        del lines[rng.randrange(1, n)]
    elif r < 0.35 and n > 1:
        lines.insert(rng.randrange(1, n), lines[rng.randrange(1, n)])
    elif r < 0.55 and n > 1:
        i = rng.randrange(1, n)
        cells = lines[i].split(",")
        cells[rng.randrange(len(cells))] = rng.choice(WEIRD_NUMS + ["", "abc", "1,2", "fluid", "wall", "left"])
        lines[i] = ",".join(cells)
    elif r < 0.6:
        lines = lines[:1]
    elif r < 0.65:
        lines = lines[1:]
    elif r < 0.7:
        lines[0] = lines[0].replace("step", "stp")
    elif r < 0.75 and n > 1:
        i = rng.randrange(1, n)
        lines[i] = lines[i][: rng.randrange(len(lines[i]) + 1)]
    elif r < 0.8:
        lines.append(lines[-1] + ",extra")
    elif r < 0.9 and n > 1:
        # Reverse the order of the data rows.
        lines = lines[:1] + lines[1:][::-1]
    else:
        i = rng.randrange(1, n) if n > 1 else 0
        cells = lines[i].split(",")
        if cells and cells[0].isdigit():
            cells[0] = str(int(cells[0]) * rng.choice([2, 10, 1000, 10 ** 9]))
        lines[i] = ",".join(cells)
    with open(p, "w") as f:
        f.write("\n".join(lines) + ("\n" if rng.random() < 0.9 else ""))


def mutate_bytes(p):
    if not os.path.lexists(p) or not stat.S_ISREG(os.lstat(p).st_mode):
        return
    try:
        b = bytearray(open(p, "rb").read())
    except Exception:
        return
    r = rng.random()
    if r < 0.3 and b:
        for _ in range(rng.randint(1, 8)):
            b[rng.randrange(len(b))] = rng.randrange(256)
    elif r < 0.5:
        b = b[: rng.randrange(len(b) + 1)]
    elif r < 0.6:
        b = bytearray()
    elif r < 0.7:
        b += os.urandom(rng.randint(1, 200))
    elif r < 0.8:
        b = bytearray(b"\0" * rng.randint(1, 5000))
    else:
        b = bytearray(b"x" * rng.randint(1, 100000))
    with open(p, "wb") as f:
        f.write(b)


def replace_entry(p, trial, victims):
    """p replaced by a FIFO, a directory, a link to a victim outside, or a dangling link."""
    if os.path.lexists(p):
        if os.path.isdir(p) and not os.path.islink(p):
            shutil.rmtree(p)
        else:
            os.remove(p)
    r = rng.random()
    if r < 0.25:
        os.mkfifo(p)
    elif r < 0.45:
        os.mkdir(p)
    elif r < 0.8:
        v = rng.choice(victims)
        os.symlink(v, p)
    else:
        os.symlink(os.path.join(trial, "nowhere", "x"), p)


def files_below(d):
    out = []
    for dd, dirs, fs in os.walk(d):
        for f in fs:
            out.append(os.path.join(dd, f))
    return out


def mutate_file(p, trial, victims):
    name = os.path.basename(p)
    # Only regular files are edited (a FIFO planted by an earlier mutation would block open()).
    if not os.path.lexists(p) or not stat.S_ISREG(os.lstat(p).st_mode):
        return
    r = rng.random()
    if r < 0.12:
        return replace_entry(p, trial, victims)
    if r < 0.17:
        return os.remove(p) if os.path.lexists(p) and not os.path.isdir(p) else None
    if name.endswith(".json"):
        return mutate_json_file(p) if rng.random() < 0.85 else mutate_bytes(p)
    if name.endswith(".csv") or name.endswith(".pvd"):
        return mutate_csv_file(p) if rng.random() < 0.85 else mutate_bytes(p)
    return mutate_bytes(p)


def mutate_dir(d, trial, victims, count=None):
    fs = [f for f in files_below(d) if not f.endswith(".sloshsph.lock")]
    for _ in range(count or rng.randint(1, 3)):
        if rng.random() < 0.08:
            # A subdirectory replaced by a link or a file.
            subs = [os.path.join(d, s) for s in ("particles", "report", "plots", "runs", "logs", "k1")
                    if os.path.isdir(os.path.join(d, s))]
            if subs:
                replace_entry(rng.choice(subs), trial, victims)
                continue
        if fs:
            try:
                mutate_file(rng.choice(fs), trial, victims)
            except OSError:
                pass  # its directory was replaced by an earlier mutation


# ---------------------------------------------------------------- case texts and --set values

KEYS = ["name", "gravity", "tank.width", "tank.height", "tank.top", "tank.wall_layers", "tank.shape", "tank.depth_z",
        "fluid.depth", "fluid.density", "fluid.viscosity", "particles.spacing", "scheme.kind", "scheme.h_over_dx",
        "scheme.alpha_pi", "scheme.beta_pi", "scheme.eta", "scheme.phi_factor", "scheme.b", "scheme.gamma",
        "scheme.free_surface_beta", "scheme.negative_pressure", "scheme.density_band", "scheme.delta",
        "scheme.sound_speed", "time.dt", "time.end", "time.settling", "time.cfl", "time.gravity_ramp",
        "excitation.kind", "excitation.amplitude", "excitation.omega", "excitation.start", "excitation.duration",
        "excitation.file", "excitation.format", "excitation.scale", "output.timeseries_interval",
        "output.snapshot_interval", "output.time_window", "output.wave_strip", "output.gauges",
        "output.pressure_smoothing", "output.checkpoint_every", "output.directory", "output.vtk", "tank.baffles",
        "fluid.blocks", "nosuch.key", "time", ""]
VALUES = WEIRD_NUMS + ["\"cfl\"", "\"keep\"", "\"clamp\"", "\"delta-sph\"", "\"ono2007\"", "\"open\"", "\"roof\"",
                       "\"box\"", "\"cylinder\"", "\"record\"", "\"none\"", "\"sinusoid\"", "[0.5]", "[0.0, 2.0]",
                       "[1.5, 0.5]", "\"/dev/zero\"", "\"/nonexistent\"", "\"x\\ny\"", "0." + "0" * 300 + "1",
                       "1" * 400, "\"" + "q" * 5000 + "\"", "[{attach=\"floor\",position=0.5,length=0.2,thickness=0.04}]",
                       "[{x=[0.0,0.3],y=[0.0,0.4]}]", "0.1", "0.2", "0.05", "2", "10", "-5", "1.0e-3"]


def random_set():
    k = rng.choice(KEYS)
    v = rng.choice(VALUES)
    if rng.random() < 0.05:
        return k  # no '='
    return f"{k}={v}"


def mutate_case_text(text):
    lines = text.split("\n")
    for _ in range(rng.randint(1, 3)):
        r = rng.random()
        i = rng.randrange(len(lines))
        if r < 0.5 and "=" in lines[i]:
            k = lines[i].split("=")[0]
            lines[i] = f"{k}= {rng.choice(VALUES)}"
        elif r < 0.6:
            del lines[i]
        elif r < 0.7:
            lines.insert(i, lines[rng.randrange(len(lines))])
        elif r < 0.8:
            lines[i] = lines[i][: rng.randrange(len(lines[i]) + 1)]
        elif r < 0.9:
            lines.insert(i, f"{rng.choice(['x', 'extra', '[tank]', '[[tank.baffles]]', '[output]'])} = 1")
        else:
            lines[i] = "".join(chr(rng.randrange(32, 0x2FF)) for _ in range(rng.randint(0, 40)))
    return "\n".join(lines)


# ---------------------------------------------------------------- scenarios

def scen_report(t, victims):
    run = rng.choice(["done", "done", "box", "dam"])
    mutate_dir(f"{t}/{run}", t, victims)
    return ["report", run], [run], []


def scen_report_failed(t, victims):
    mutate_dir(f"{t}/blow", t, victims)
    return ["report", "blow"], ["blow"], []


def scen_compare(t, victims):
    runs = rng.choice([["done", "done2"], ["done", "done2"], ["done", "box"], ["box", "done", "dam"]])
    mutate_dir(f"{t}/{rng.choice(runs)}", t, victims)
    out = rng.choice(["cmp", "newcmp", "done", "done2", "st", "sw", "int", "."])
    args = ["compare"] + runs + ["--out", out] + (["--force"] if rng.random() < 0.7 else [])
    if out == "cmp" and rng.random() < 0.5:
        mutate_dir(f"{t}/cmp", t, victims)
    return args, [out], runs


def scen_resume(t, victims):
    mutate_dir(f"{t}/int", t, victims)
    args = ["run", "--resume", "int", "--backend", "cpu", "--quiet"]
    if rng.random() < 0.3:
        args += ["--set", rng.choice(["time.end=0.5", "time.end=0.01", "scheme.alpha_pi=0.05", "time.dt=2e-3",
                                      "scheme.kind=\"delta-sph\"", "fluid.density=2", random_set()])]
    return args, ["int"], []


def scen_run_force(t, victims):
    target = rng.choice(["done", "int", "blow", "cmp", "st", "sw", "swp", "st/k1", "sw/runs", "new", "."])
    if os.path.isdir(f"{t}/{target}") and rng.random() < 0.6:
        mutate_dir(f"{t}/{target}", t, victims)
    args = ["run", "case.toml", "--out", target, "--backend", "cpu", "--quiet", "--set", "time.end=0.1"] + TINY
    if rng.random() < 0.8:
        args.append("--force")
    return args, [target], []


def scen_study(t, victims):
    target = rng.choice(["st", "done", "cmp", "sw", "newst", "."])
    if os.path.isdir(f"{t}/{target}") and rng.random() < 0.5:
        mutate_dir(f"{t}/{target}", t, victims)
    fac = rng.choice(["1", "1,2", "0", "1,1", "", "4294967296", "a", "1,-1"])
    args = ["study", "spacing", "case.toml", "--factors", fac, "--out", target, "--backend", "cpu", "--quiet",
            "--set", "time.end=0.05"] + TINY
    if rng.random() < 0.7:
        args.append("--force")
    return args, [target], []


def scen_collect(t, victims):
    d = rng.choice(["sw", "swp"])
    r = rng.random()
    if r < 0.4:
        mutate_json_file(f"{t}/{d}/sweep.json")
    elif r < 0.5:
        mutate_file(f"{t}/{d}/sweep.json", t, victims)
    else:
        mutate_dir(f"{t}/{d}", t, victims)
    return ["sweep", "collect", d], [d], []


def scen_status(t, victims):
    d = rng.choice(["sw", "swp"])
    mutate_dir(f"{t}/{d}", t, victims) if rng.random() < 0.5 else mutate_json_file(f"{t}/{d}/sweep.json")
    return ["sweep", "status", d], [], []


def scen_run_one(t, victims):
    d = rng.choice(["sw", "swp"])
    if rng.random() < 0.6:
        mutate_json_file(f"{t}/{d}/sweep.json")
    else:
        mutate_dir(f"{t}/{d}", t, victims)
    idx = rng.choice(["0", "1", "2", "99999999999", "-1"])
    return ["sweep", "run-one", d, "--index", idx, "--backend", "cpu", "--threads", "1"], [d], []


def scen_sweep_file(t, victims):
    text = open(f"{t}/s.toml").read()
    r = rng.random()
    if r < 0.7:
        text = mutate_case_text(text)
    else:
        text = text.replace("values = [3.0, 4.0]", rng.choice([
            "values = []", "from = 1.0\nto = 2.0\npoints = 100000", "values = [1e300]", "values = [\"" + "l" * 300 + "\"]",
            "from = 0.5\nto = 1.5\npoints = 3\nin = \"omega1\"", "values = [3.0, 3.0]", "values = [nan]"]))
    with open(f"{t}/m.toml", "w") as f:
        f.write(text)
    out = rng.choice(["msw", "sw", "swp", "done", "."])
    args = ["sweep", "m.toml", "--out", out]
    args += ["--prepare-only"] if rng.random() < 0.7 else ["--jobs", "1", "--backend", "cpu", "--threads", "1"]
    if rng.random() < 0.3:
        args += ["--set", random_set()]
    return args, [out], []


def scen_check_set(t, victims):
    args = ["check", "case.toml"]
    for _ in range(rng.randint(1, 3)):
        args += ["--set", random_set()]
    return args, [], []


def scen_check_case(t, victims):
    with open(f"{t}/m.toml", "w") as f:
        f.write(mutate_case_text(open(f"{t}/case.toml").read()))
    return ["check", "m.toml"] + (["--set", random_set()] if rng.random() < 0.3 else []), [], []


def scen_run_case(t, victims):
    with open(f"{t}/m.toml", "w") as f:
        f.write(mutate_case_text(open(f"{t}/case.toml").read()))
    extra = ["--set", random_set()] if rng.random() < 0.3 else []
    return ["run", "m.toml", "--out", "mrun", "--backend", "cpu", "--quiet", "--set", "time.end=0.05"] + TINY + extra, \
        ["mrun"], []


def scen_run_set(t, victims):
    args = ["run", "case.toml", "--out", "srun", "--backend", "cpu", "--quiet", "--set", "time.end=0.05"] + TINY
    args += ["--set", random_set()]
    return args, ["srun"], []


def scen_bench(t, victims):
    args = ["bench", "--case", "case.toml", "--backend", "cpu", "--out", rng.choice(["b.csv", "done/summary.json",
                                                                                      "nowhere/b.csv", "b"])]
    args += ["--factors", rng.choice(["1", "0", "", "1,1", "64"]), "--steps", rng.choice(["1", "0", "5",
                                                                                          "18446744073709551615"])]
    args += ["--warmup", rng.choice(["0", "1", "18446744073709551615"])]
    args += ["--set", "particles.spacing=0.05"]
    if rng.random() < 0.3:
        args += ["--threads", rng.choice(["0", "1", "100000"])]
    if rng.random() < 0.3:
        args += ["--bandwidth", rng.choice(["0", "-1", "nan", "1e300", "10"])]
    if rng.random() < 0.2:
        args.append("--profile")
    return args, ["b.csv", "b.svg", "b.passes.csv", "b", "b.svg"], []


def scen_args(t, victims):
    """Nonsense arguments for any subcommand."""
    pool = ["run", "check", "report", "compare", "study", "sweep", "bench", "adapters", "--resume", "--out", "--force",
            "--set", "--threads", "--backend", "--adapter", "--workgroup", "0", "99999", "done", "case.toml",
            "/dev/zero", "s.toml", "spacing", "run-one", "status", "collect", "--index", "-1", "sw", "--jobs", "x",
            "--report", "--profile", "--quiet", "gpu", "cpu", "auto", "--factors", "1,2", "--scheduler", "slurm"]
    args = [rng.choice(pool) for _ in range(rng.randint(1, 6))]
    if args[0] in ("run", "study", "bench", "sweep"):
        # Whatever else they say, small and short.
        args += ["--set", "time.end=0.05", "--set", "particles.spacing=0.05", "--steps", "2"] if args[0] == "bench" \
            else ["--set", "time.end=0.05", "--set", "particles.spacing=0.05"]
    # Only outputs named after --out may be written: a missing run is what the tally reports.
    return args, ["*"], []


SCENARIOS = [(scen_report, 12), (scen_report_failed, 3), (scen_compare, 10), (scen_resume, 10), (scen_run_force, 8),
             (scen_study, 5), (scen_collect, 10), (scen_status, 5), (scen_run_one, 8), (scen_sweep_file, 8),
             (scen_check_set, 10), (scen_check_case, 6), (scen_run_case, 5), (scen_run_set, 5), (scen_bench, 3),
             (scen_args, 3)]


def pick():
    total = sum(w for _, w in SCENARIOS)
    r = rng.uniform(0, total)
    for s, w in SCENARIOS:
        r -= w
        if r <= 0:
            return s
    return SCENARIOS[-1][0]


def plant_sentinels(t):
    for d, dirs, _ in os.walk(t):
        dirs[:] = [x for x in dirs if not os.path.islink(os.path.join(d, x))]
        with open(os.path.join(d, "zz-mine.txt"), "w") as f:
            f.write("mine\n")


def main():
    make_templates()
    os.makedirs(WORK, exist_ok=True)
    outside = f"{WORK}/outside"
    os.makedirs(outside, exist_ok=True)
    victims = []
    for i in range(3):
        v = f"{outside}/victim{i}"
        with open(v, "w") as f:
            f.write("victim\n")
        victims.append(v)
    os.makedirs(f"{outside}/vdir", exist_ok=True)
    victims.append(f"{outside}/vdir")
    tally, bugs, slow, samples = {}, [], [], {}
    for k in range(N):
        t = f"{WORK}/t"
        if os.path.exists(t):
            subprocess.run(["chmod", "-R", "u+rwX", t])
            shutil.rmtree(t)
        shutil.copytree(TEMPL, t, symlinks=True)
        plant_sentinels(t)
        scen = pick()
        args, areas, inputs = scen(t, victims)
        before, before_out = tree(t), tree(outside)
        rc, out, secs = sh(args, t, timeout=60)
        after, after_out = tree(t), tree(outside)
        name = scen.__name__
        tally.setdefault(name, {}).setdefault(rc, 0)
        tally[name][rc] += 1
        samples.setdefault((name, rc), [])
        if len(samples[(name, rc)]) < 3:
            samples[(name, rc)].append((args, out.strip().splitlines()[-1:] if out.strip() else []))
        problems = []
        if rc == "timeout":
            problems.append("timeout (hang?)")
        elif rc not in OK_CODES:
            problems.append(f"exit {rc}")
        if "panicked" in out:
            problems.append("panic message")
        if before_out != after_out:
            problems.append("changed outside the trial directory: " + str(
                [p for p in set(before_out) | set(after_out) if before_out.get(p) != after_out.get(p)][:5]))
        changed = [p for p in set(before) | set(after) if before.get(p) != after.get(p)]
        for p in changed:
            if os.path.basename(p) == "zz-mine.txt":
                problems.append(f"sentinel {p} {('lost' if p not in after else 'changed')}")
            elif "*" in areas:
                pass
            elif not inside(p, [a for a in areas if a != "."]) and not ("." in areas and os.sep not in p):
                problems.append(f"changed outside the output area: {p}")
            elif inside(p, inputs):
                problems.append(f"input changed: {p}")
        if rc == 2:
            # Refused: nothing touched but a lock file created and planted temporary files
            # removed (as entries) by the owner rule.
            touched = [p for p in changed if not (p.endswith(".lock") or
                                                  (p.endswith(".tmp") and p not in after))]
            if touched:
                problems.append(f"refused (exit 2) but changed {touched[:5]}")
        if len(out) > 20000:
            problems.append(f"{len(out)} bytes of output")
        if secs > 20:
            slow.append((k, name, args, secs))
        if problems:
            bugs.append((k, name, args, rc, problems, out[-600:]))
            print("FOUND", k, name, args, rc, problems, out[-300:].replace("\n", " | "), flush=True)
            keep = f"{WORK}/bug-{k}"
            subprocess.run(["cp", "-a", t, keep])
        if k % 100 == 0:
            print(f"{k}/{N} bugs {len(bugs)}", flush=True)
    codes = {}
    for d in tally.values():
        for c, n in d.items():
            codes[str(c)] = codes.get(str(c), 0) + n
    print(json.dumps({"trials": N, "tally": {s: {str(c): n for c, n in d.items()} for s, d in tally.items()},
                      "exit codes": codes, "findings": len(bugs), "slow": len(slow)}, indent=1))
    for b in bugs[:40]:
        print("BUG", b[0], b[1], b[2], b[3], b[4])
        print("   ", b[5].replace("\n", "\n    ")[-600:])
    for s in slow[:20]:
        print("SLOW", s)
    with open(f"{WORK}/samples.txt", "w") as f:
        for (name, rc), v in sorted(samples.items(), key=lambda x: (x[0][0], str(x[0][1]))):
            for args, last in v:
                f.write(f"{name} {rc} {' '.join(args)[:200]}\n    {last[0][:300] if last else ''}\n")
    return 1 if bugs else 0


sys.exit(main())
