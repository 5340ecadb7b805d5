#!/usr/bin/env python3
"""Validates the repository's scene files against docs/scene.schema.json.

Usage: python3 tests/schema/validate_scenes.py REPO_ROOT [--list]

- Every scene file in the repository must validate. A scene file is a *.json
  file whose top level is an object with a "version" key, outside build*/,
  hidden folders, tests/data/, docs/profiles/, and not CMakePresets.json or
  tests/stability/cases.json.
- The schema must refuse what the loader (assets/scene_file.cpp) refuses
  that a schema can express: unknown keys at every level, spot keys on a
  point light, position and orbit together, and so on. Each case is
  assets/scenes/demo.json with one change.
- The annotated example in docs/scene-format.md (its first ```json block)
  must validate.

Prints one line per failure, "PATH: JSON-PATH: message", then
"validate_scenes: N scenes valid". Exits 1 if anything failed, 2 on bad usage
or a missing jsonschema module. Needs python3-jsonschema (4.10 or later).
"""
import copy
import fnmatch
import json
import os
import re
import sys

try:
    import jsonschema
except ImportError:
    sys.stderr.write("validate_scenes: the jsonschema module is missing (Debian: apt install python3-jsonschema)\n")
    sys.exit(2)

SCHEMA = "docs/scene.schema.json"
FORMAT_DOC = "docs/scene-format.md"
DEMO = "assets/scenes/demo.json"

# Relative paths (with /) of JSON files that are not scenes, as globs.
NOT_SCENES = [
    "CMakePresets.json",
    "CMakeUserPresets.json",
    "tests/stability/cases.json",
    "docs/profiles/*.json",
    "tests/data/*",
]


def json_path(parts):
    """The loader's spelling of a JSON path: lights[2].attenuation."""
    out = ""
    for p in parts:
        if isinstance(p, int):
            out += "[%d]" % p
        else:
            out += ("." if out else "") + str(p)
    return out or "(top level)"


def message(error):
    """jsonschema's message, said plainly for the schema's key rules."""
    rule = error.validator_value
    keys = lambda subs: ", ".join('"%s"' % k for s in subs for k in s["required"])
    only_required = lambda subs: isinstance(subs, list) and all(
        isinstance(s, dict) and list(s) == ["required"] for s in subs)
    if error.validator == "oneOf" and only_required(rule):
        return "expected exactly one of %s" % keys(rule)
    if error.validator == "not" and isinstance(rule, dict):
        if list(rule) == ["required"]:
            return "%s is not allowed here" % keys([rule])
        if list(rule) == ["anyOf"] and only_required(rule["anyOf"]):
            return "%s are not allowed here (spot lights only)" % keys(rule["anyOf"])
        if rule == {"items": {"const": 0}}:
            return "expected numbers not all 0"
    text = error.message
    return text if len(text) <= 200 else text[:197] + "..."


def errors_of(validator, instance):
    """(json path, message) of each error, sorted by path."""
    found = [(json_path(e.absolute_path), message(e)) for e in validator.iter_errors(instance)]
    return sorted(found)


def is_excluded(rel):
    parts = rel.split("/")
    if any(p.startswith(".") for p in parts):
        return True
    if parts[0].startswith("build"):
        return True
    return any(fnmatch.fnmatch(rel, pat) for pat in NOT_SCENES)


def find_json_files(root):
    out = []
    for folder, dirs, files in os.walk(root):
        rel_folder = os.path.relpath(folder, root).replace(os.sep, "/")
        rel_folder = "" if rel_folder == "." else rel_folder + "/"
        # Do not descend into hidden or build folders.
        dirs[:] = sorted(d for d in dirs if not is_excluded(rel_folder + d))
        for f in sorted(files):
            if f.endswith(".json") and not is_excluded(rel_folder + f):
                out.append(rel_folder + f)
    return out


def first_json_block(markdown):
    m = re.search(r"^```json[ \t]*\n(.*?)^```", markdown, re.S | re.M)
    return m.group(1) if m else None


def refusal_cases(demo):
    """(name, where, scene) cases the schema must refuse, each demo.json with one change."""
    cases = []

    def case(name, where, change):
        s = copy.deepcopy(demo)
        change(s)
        cases.append((name, where, s))

    case("unknown top-level key", "colour", lambda s: s.__setitem__("colour", 1))
    case("unknown key in a light", "lights[0].colour", lambda s: s["lights"][0].__setitem__("colour", [1, 1, 1]))
    case("unknown key in the camera", "camera.fov", lambda s: s["camera"].__setitem__("fov", 50))
    case("unknown key in an orbit", "lights[1].orbit.speed", lambda s: s["lights"][1]["orbit"].__setitem__("speed", 1))
    case("unknown key in a material", "materials.plaster.colour",
         lambda s: s["materials"]["plaster"].__setitem__("colour", [1, 1, 1]))
    case("unknown key in a surface", "surfaces[1].name", lambda s: s["surfaces"][1].__setitem__("name", "wall"))
    case("unknown key in a quad", "surfaces[1].quad.w", lambda s: s["surfaces"][1]["quad"].__setitem__("w", [0, 0, 1]))
    case("unknown key in a transform", "surfaces[4].transform.spin",
         lambda s: s["surfaces"].append({"mesh": "x.drc", "transform": {"spin": 1}}))
    case("missing version", "version", lambda s: s.pop("version"))
    case("version 2", "version", lambda s: s.__setitem__("version", 2))
    case("spot key on a point light", "lights[0].cutoff_deg", lambda s: s["lights"][0].__setitem__("cutoff_deg", 30))
    case("position and orbit", "lights[1].orbit", lambda s: s["lights"][1].__setitem__("position", [0, 1, 0]))
    case("neither position nor orbit", "lights[0].position", lambda s: s["lights"][0].pop("position"))
    case("spot without direction", "lights[2].direction", lambda s: s["lights"][2].pop("direction"))
    case("spot without cutoff_deg", "lights[2].cutoff_deg", lambda s: s["lights"][2].pop("cutoff_deg"))
    case("cutoff_deg over 90", "lights[2].cutoff_deg", lambda s: s["lights"][2].__setitem__("cutoff_deg", 120))
    case("exponent over 128", "lights[2].exponent", lambda s: s["lights"][2].__setitem__("exponent", 200))
    case("attenuation all 0", "lights[0].attenuation", lambda s: s["lights"][0].__setitem__("attenuation", [0, 0, 0]))
    case("negative colour", "lights[0].color", lambda s: s["lights"][0].__setitem__("color", [1, -1, 0]))
    case("unknown light type", "lights[0].type", lambda s: s["lights"][0].__setitem__("type", "area"))
    case("static not a boolean", "lights[0].static", lambda s: s["lights"][0].__setitem__("static", 1))
    case("orbit without period", "lights[1].orbit.period_frames", lambda s: s["lights"][1]["orbit"].pop("period_frames"))
    case("base_color over 1", "materials.panel.base_color",
         lambda s: s["materials"]["panel"].__setitem__("base_color", [1.5, 0, 0]))
    case("materials as an array", "materials", lambda s: s.__setitem__("materials", [{"base_color": [1, 1, 1]}]))
    case("two kinds of surface", "surfaces[1]", lambda s: s["surfaces"][1].__setitem__("gltf", "room.glb"))
    case("transform on a quad", "surfaces[1].transform",
         lambda s: s["surfaces"][1].__setitem__("transform", {"scale": 2}))
    case("uv_scale on a mesh", "surfaces[4].uv_scale", lambda s: s["surfaces"].append({"mesh": "x.drc", "uv_scale": [2, 2]}))
    case("material on a glTF file", "surfaces[4].material",
         lambda s: s["surfaces"].append({"gltf": "x.glb", "material": "plaster"}))
    case("zero scale", "surfaces[4].transform.scale",
         lambda s: s["surfaces"].append({"mesh": "x.drc", "transform": {"scale": [1, 0, 1]}}))
    case("coordinate past 2^62", "surfaces[1].quad.origin[0]",
         lambda s: s["surfaces"][1]["quad"].__setitem__("origin", [1e19, 0, 0]))
    case("zero field of view", "camera.fov_y_deg", lambda s: s["camera"].__setitem__("fov_y_deg", 0))
    case("vector of 2", "ambient", lambda s: s.__setitem__("ambient", [0.1, 0.1]))
    return cases


def main(argv):
    args = [a for a in argv[1:] if not a.startswith("--")]
    listing = "--list" in argv[1:]
    if len(args) != 1:
        sys.stderr.write("usage: validate_scenes.py REPO_ROOT [--list]\n")
        return 2
    root = args[0]
    failures = []  # (path, json path, message)

    schema_file = os.path.join(root, SCHEMA)
    with open(schema_file, encoding="utf-8") as f:
        schema = json.load(f)
    cls = jsonschema.validators.validator_for(schema, default=jsonschema.Draft7Validator)
    try:
        cls.check_schema(schema)
    except jsonschema.exceptions.SchemaError as e:
        print("%s: %s: the schema is not valid: %s" % (SCHEMA, json_path(e.absolute_path), e.message))
        return 1
    validator = cls(schema)

    # 1. Every scene file in the repository.
    valid = 0
    scenes = []
    for rel in find_json_files(root):
        try:
            with open(os.path.join(root, rel), encoding="utf-8") as f:
                data = json.load(f)
        except (ValueError, OSError) as e:
            failures.append((rel, "(top level)", "not readable JSON: %s" % e))
            continue
        if not isinstance(data, dict) or "version" not in data:
            continue  # not a scene
        scenes.append(rel)
        errs = errors_of(validator, data)
        for where, what in errs:
            failures.append((rel, where, what))
        if not errs:
            valid += 1
            if listing:
                print("valid: %s" % rel)

    # 2. The annotated example in docs/scene-format.md.
    doc_file = os.path.join(root, FORMAT_DOC)
    try:
        with open(doc_file, encoding="utf-8") as f:
            block = first_json_block(f.read())
    except OSError as e:
        block = None
        failures.append((FORMAT_DOC, "(top level)", "cannot read: %s" % e))
    else:
        if block is None:
            failures.append((FORMAT_DOC, "(top level)", "no ```json block"))
    if block is not None:
        try:
            example = json.loads(block)
        except ValueError as e:
            failures.append((FORMAT_DOC + " (first json block)", "(top level)", "malformed JSON: %s" % e))
        else:
            for where, what in errors_of(validator, example):
                failures.append((FORMAT_DOC + " (first json block)", where, what))

    # 3. What the loader refuses, the schema refuses.
    with open(os.path.join(root, DEMO), encoding="utf-8") as f:
        demo = json.load(f)
    if errors_of(validator, demo):
        failures.append((DEMO, "(top level)", "not valid, so the refusal checks below mean nothing"))
    else:
        for name, where, scene in refusal_cases(demo):
            if validator.is_valid(scene):
                failures.append((SCHEMA, where, "accepts %s (the loader refuses it)" % name))

    for path, where, what in failures:
        print("%s: %s: %s" % (path, where, what))
    print("validate_scenes: %d scenes valid" % valid)
    if failures:
        print("validate_scenes: %d failures (%d scene files found)" % (len(failures), len(scenes)))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
