#!/usr/bin/env python3
"""Holds every #include of the library to the layers' direction
(docs/architecture.md, "Layers"). A unit test runs it; it exits 1 naming
each include that crosses a layer the wrong way, and each file of a pure
layer (model, lighting, assets) that reaches a GL or EGL header through
any chain of includes.

Usage: check_layers.py [REPOSITORY_ROOT]
"""
import os
import re
import sys

# What each folder's files may include of the project (by folder), besides
# their own folder. Files of platform/ that pure layers may include are
# listed apart: they must themselves stay free of GL and EGL.
ALLOWED = {
    "include/lucent": set(),
    "platform": {"include/lucent"},
    "model": {"include/lucent", "platform:pure"},
    "lighting": {"model", "include/lucent", "platform:pure"},
    "assets": {"model", "include/lucent", "platform:pure"},
    "gl": {"lighting", "model", "platform", "include/lucent"},
    "render/methods": {"gl", "lighting", "model", "platform", "include/lucent"},
    "render": {"render/methods", "gl", "lighting", "model", "platform", "include/lucent"},
    "api": {"render", "render/methods", "gl", "lighting", "model", "assets", "platform", "include/lucent"},
}
PURE_PLATFORM = {"platform/result.hpp", "platform/frame_size.hpp"}
PURE_LAYERS = {"model", "lighting", "assets", "include/lucent"}
GL_HEADER = re.compile(r"^(GLES2|GLES3|EGL|KHR|GL)/")
INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def layer_of(path):
    for layer in sorted(ALLOWED, key=len, reverse=True):
        if path.startswith(layer + "/"):
            return layer
    return None


def resolve(root, name):
    for candidate in (name, "include/" + name):
        if os.path.isfile(os.path.join(root, candidate)):
            return candidate
    return None


def main():
    root = os.path.abspath(sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), ".."))
    files = set()  # a folder inside another layer's (render/methods) is walked twice
    for layer in ALLOWED:
        for dirpath, _, names in os.walk(os.path.join(root, layer)):
            for n in names:
                if n.endswith((".hpp", ".cpp", ".h")):
                    files.add(os.path.relpath(os.path.join(dirpath, n), root))
    files = sorted(files)
    includes = {}  # file -> ([project files], [system headers])
    problems = []

    def scan(f):
        if f in includes:
            return includes[f]
        with open(os.path.join(root, f), encoding="utf-8") as fh:
            text = fh.read()
        project, system = [], []
        for kind, name in INCLUDE.findall(text):
            target = resolve(root, name) if kind == '"' else None
            if target is None:
                target = resolve(root, name)  # <lucent/lucent.hpp> from include/
            if target is not None:
                project.append(target)
            else:
                system.append(name)
        includes[f] = (project, system)
        return includes[f]

    for f in sorted(files):
        layer = layer_of(f)
        project, _ = scan(f)
        for target in project:
            to = layer_of(target)
            if to is None or to == layer:
                continue
            allowed = ALLOWED[layer]
            if to in allowed or (to == "platform" and "platform:pure" in allowed and target in PURE_PLATFORM):
                continue
            problems.append(f"{f}: includes {target} ({layer}/ may not include {to}/)")

    # The pure layers, and the platform files they may include, through every chain.
    pure = [f for f in files if layer_of(f) in PURE_LAYERS] + sorted(PURE_PLATFORM)
    for f in sorted(pure):
        seen, stack, chain = set(), [(f, [f])], None
        while stack and chain is None:
            cur, path = stack.pop()
            if cur in seen or not os.path.isfile(os.path.join(root, cur)):
                continue
            seen.add(cur)
            project, system = scan(cur)
            for name in system:
                if GL_HEADER.match(name):
                    chain = path + [name]
                    break
            for target in project:
                stack.append((target, path + [target]))
        if chain:
            problems.append(f"{f}: reaches the GL header {chain[-1]} through " + " -> ".join(chain[:-1]))

    for p in problems:
        print("check_layers: " + p)
    if problems:
        return 1
    print(f"check_layers: {len(files)} files hold to the layers")
    return 0


if __name__ == "__main__":
    sys.exit(main())
