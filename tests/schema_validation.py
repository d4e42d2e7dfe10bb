#!/usr/bin/env python3
"""The JSON Schemas of docs/schema/ against real files, with a real validator (jsonschema).

Every diagram and sweep file of the repository must validate; each wrong file below must be
rejected, for the reason given. Run by ctest as
    schema_validation.py SOURCE_DIR
Exits 77 (ctest's skip) when python3-jsonschema or python3-yaml is missing.
"""
import pathlib
import subprocess
import sys

try:
    import jsonschema
    import yaml
except ImportError as missing:
    print(f"skipped: {missing} (tools/install_deps.sh installs python3-jsonschema, python3-yaml)")
    sys.exit(77)

import json

# A valid diagram that each wrong case changes in one place.
GOOD = """
wiresim: 1
parameters: {k: 2, den: [1, k]}
simulation: {stop_time: 5, solver: rk4, max_step: .inf}
blocks:
  src: {type: Step, time: 1}
  err: {type: Sum, signs: "+-"}
  plant: {type: TransferFcn, num: [1], den: den}
  scope: {type: Scope, inputs: [y]}
connections:
  - src -> err.in1
  - plant -> err.in2, scope.y
  - err -> plant
"""

WRONG_DIAGRAMS = {
    "no format version": GOOD.replace("wiresim: 1\n", ""),
    "format version 2": GOOD.replace("wiresim: 1", "wiresim: 2"),
    "unknown top-level key": GOOD + "extra: 1\n",
    "no blocks": "wiresim: 1\nconnections: []\n",
    "unknown block type": GOOD.replace("type: Step", "type: Stepp"),
    "block without a type": GOOD.replace("{type: Step, time: 1}", "{time: 1}"),
    "unknown parameter": GOOD.replace("time: 1}", "time: 1, tme: 2}"),
    "required parameter missing": GOOD.replace("num: [1], ", ""),
    "text given a number": GOOD.replace('signs: "+-"', "signs: 3"),
    "boolean given a number": GOOD.replace("{type: Step, time: 1}",
                                           "{type: Sign, zero_crossing: 1}"),
    "matrix nested too deep": GOOD.replace("den: den", "den: [[[1]]]"),
    "bad block name": GOOD.replace("  src:", "  1src:").replace("- src", "- 1src"),
    "unknown simulation key": GOOD.replace("stop_time: 5", "stop_tim: 5"),
    "unknown solver": GOOD.replace("solver: rk4", "solver: ode45"),
    "bad algebraic_loops": GOOD.replace("solver: rk4", "algebraic_loops: ignore"),
    "connection without an arrow": GOOD.replace("- err -> plant", "- err plant"),
    "connection to a list": GOOD.replace("- err -> plant", "- [err, plant]"),
    "scope inputs as a mapping": GOOD.replace("inputs: [y]", "inputs: {y: 1}"),
    "workspace name with a dot": GOOD.replace("{k: 2,", "{k.x: 2,"),
}

GOOD_SWEEP = """
wiresim_sweep: 1
diagram: d.yaml
set: {x_d: 1}
grid:
  delay: {from: 0, to: 0.1, count: 3}
  pid.zero_crossing: [true, false]
random: {runs: 2, seed: 7, draw: {Mp: {uniform: [0.9, 1.3]}, l: {normal: [0.07, 0.005]}}}
metrics: {x_end: final(scope.x), settle: "settling_time(scope.x, 1, 0.02)"}
keep: failed
"""

WRONG_SWEEPS = {
    "no format version": GOOD_SWEEP.replace("wiresim_sweep: 1\n", ""),
    "no diagram": GOOD_SWEEP.replace("diagram: d.yaml\n", ""),
    "unknown key": GOOD_SWEEP + "jobs: 4\n",
    "keep something else": GOOD_SWEEP.replace("keep: failed", "keep: some"),
    "linspace without count": GOOD_SWEEP.replace(", count: 3", ""),
    "linspace with a typo": GOOD_SWEEP.replace("count: 3", "cont: 3"),
    "unknown distribution": GOOD_SWEEP.replace("uniform: [0.9, 1.3]", "beta: [1, 2]"),
    "distribution with three numbers": GOOD_SWEEP.replace("[0.9, 1.3]", "[0.9, 1.3, 2]"),
    "unknown metric function": GOOD_SWEEP.replace("final(scope.x)", "last(scope.x)"),
    "random without runs": GOOD_SWEEP.replace("runs: 2, ", ""),
}


def validator(path):
    schema = json.loads(path.read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def repository_files(source):
    try:
        listed = subprocess.run(["git", "-C", str(source), "ls-files", "*.yaml"],
                                capture_output=True, text=True, check=True).stdout.split()
        return [source / f for f in listed]
    except (OSError, subprocess.CalledProcessError):
        return sorted(p for p in source.rglob("*.yaml")
                      if not any(part.startswith(("build", ".")) for part in p.parts))


def main():
    source = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    diagram = validator(source / "docs/schema/diagram.schema.json")
    sweep = validator(source / "docs/schema/sweep.schema.json")
    failures, checked = [], {"diagram": 0, "sweep": 0}
    for path in repository_files(source):
        document = yaml.safe_load(path.read_text())
        kind = "sweep" if isinstance(document, dict) and "wiresim_sweep" in document else "diagram"
        if kind == "diagram" and not (isinstance(document, dict) and "wiresim" in document):
            continue  # not a wiresim file (a CI configuration, say)
        if path.parent.name == "sweeps" and kind != "sweep":
            failures.append(f"{path.relative_to(source)}: in a sweeps folder but no sweep file")
        errors = list((sweep if kind == "sweep" else diagram).iter_errors(document))
        checked[kind] += 1
        for e in errors:
            failures.append(f"{path.relative_to(source)}: {'/'.join(map(str, e.path))}: {e.message}")
    if checked["diagram"] < 20 or checked["sweep"] < 1:
        failures.append(f"only {checked['diagram']} repository diagrams and {checked['sweep']} "
                        "sweeps found")
    for name, v, good, wrong in (("diagram", diagram, GOOD, WRONG_DIAGRAMS),
                                 ("sweep", sweep, GOOD_SWEEP, WRONG_SWEEPS)):
        for e in v.iter_errors(yaml.safe_load(good)):
            failures.append(f"the good {name} of this test is rejected: {e.message}")
        for why, text in wrong.items():
            if text == good:
                failures.append(f"wrong {name} '{why}' is the good one: fix the test")
            elif v.is_valid(yaml.safe_load(text)):
                failures.append(f"wrong {name} accepted: {why}")
    for f in failures:
        print(f)
    print(f"{checked['diagram']} diagrams and {checked['sweep']} sweeps of the repository, "
          f"{len(WRONG_DIAGRAMS) + len(WRONG_SWEEPS)} wrong files: {len(failures)} problems")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
