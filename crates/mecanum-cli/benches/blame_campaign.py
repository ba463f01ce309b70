"""For every numeric value of the given scenario files, substitute bad values (1e308, -1e308,
0, -1, 1e-300, nan, inf) and check that each refusal (`mecanum design`, exit 2) names the key
that was changed, or its table for a check between tables (a path that starts far from
`initial.pose` names `trajectory`). `design` reads and checks the whole file and designs the
controller, so it takes complete hybrid-LQR scenarios only.

    python3 crates/mecanum-cli/benches/blame_campaign.py target/debug/mecanum \
        fixtures/scenarios/paper*.toml fixtures/scenarios/platform*.toml \
        fixtures/scenarios/waypoints.toml fixtures/guide/my-robot.toml \
        fixtures/guide/my-robot-tuned.toml
"""
import json
import pathlib
import subprocess
import sys
import tempfile
import tomllib
BIN = sys.argv[1]
FILES = sys.argv[2:]
BAD = ["1e308", "-1e308", "0.0", "-1.0", "1e-300", "nan", "inf"]

def paths(obj, prefix=()):
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from paths(v, prefix + (k,))
    elif isinstance(obj, list):
        if all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in obj):
            for i, _ in enumerate(obj):
                yield prefix + (i,)
    elif isinstance(obj, (int, float)) and not isinstance(obj, bool):
        yield prefix

def toml_value(v):
    if isinstance(v, bool): return "true" if v else "false"
    if isinstance(v, (int, float)): return repr(v) if not isinstance(v, float) else repr(v)
    if isinstance(v, str): return json.dumps(v)
    if isinstance(v, list): return "[" + ", ".join(toml_value(x) for x in v) + "]"
    raise TypeError(v)

def dump(obj):
    out = []
    def table(d, name):
        scalars = {k: v for k, v in d.items() if not isinstance(v, dict)}
        if name: out.append(f"[{name}]")
        for k, v in scalars.items(): out.append(f"{k} = {toml_value(v)}")
        for k, v in d.items():
            if isinstance(v, dict): table(v, f"{name}.{k}" if name else k)
    table(obj, "")
    return "\n".join(out) + "\n"

def setp(obj, path, raw):
    *head, last = path
    for k in head: obj = obj[k]
    obj[last] = raw

total = wrong = 0
for f in FILES:
    base = tomllib.loads(pathlib.Path(f).read_text())
    for path in paths(base):
        for bad in BAD:
            obj = tomllib.loads(pathlib.Path(f).read_text())
            marker = "@@BAD@@"
            setp(obj, path, marker)
            text = dump(obj).replace('"@@BAD@@"', bad)
            with tempfile.TemporaryDirectory() as d:
                p = pathlib.Path(d) / "s.toml"; p.write_text(text)
                for csv in pathlib.Path(f).parent.glob("*.csv"):
                    (pathlib.Path(d) / csv.name).write_text(csv.read_text())
                r = subprocess.run([BIN, "design", str(p), "--out", str(pathlib.Path(d) / "o")], capture_output=True, text=True)
            if r.returncode != 2: continue
            total += 1
            key = ".".join(str(k) for k in path if not isinstance(k, int))
            table = key.split(".")[0]
            if key not in r.stderr and f"key `{table}` =" not in r.stderr:
                wrong += 1
                print(f"{f}: {key}{list(k for k in path if isinstance(k,int))} = {bad}: {r.stderr.strip()[:200]}")
print(f"{wrong} of {total} refusals do not name the changed key")
